/* A parameter read only in initialization mode, as some exporters do (one of the 20-sim FMUs of
 * libcosim's OSP crane demo honours its mt0_init only there), and a fixed communication step.
 *
 *   fmi2EnterInitializationMode resets p to its default (1), as the FMU's own start value: a value
 *   set before it is lost; one set in initialization mode is kept and latched into y on exit.
 *   y = p, h_min = the shortest communication step the FMU was given (its modelDescription says
 *   canHandleVariableCommunicationStepSize="false"). */
#include <float.h>
#include <stdlib.h>
#include "fmi2Functions.h"
#define OWN_ENTER_INITIALIZATION
#include "fmi2_common.h"

enum { VR_P = 0, VR_Y = 1, VR_H_MIN = 2 };

typedef struct {
    double p, y, h_min;
} InitOnly;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)guid; (void)resources; (void)cb; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    InitOnly *m = calloc(1, sizeof(InitOnly));
    if (!m) return NULL;
    m->p = 1.0;
    m->h_min = DBL_MAX;
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { ((InitOnly *)c)->p = 1.0; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { InitOnly *m = c; m->y = m->p; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    InitOnly *m = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_P: value[i] = m->p; break;
        case VR_Y: value[i] = m->y; break;
        case VR_H_MIN: value[i] = m->h_min; break;
        default: return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    InitOnly *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_P) return fmi2Error;
        m->p = value[i];
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    (void)t; (void)noSetPrior;
    InitOnly *m = c;
    if (h < m->h_min) m->h_min = h;
    return fmi2OK;
}
