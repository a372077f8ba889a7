/* The oracle's Real blocks as plain C FMI 2.0 co-simulation FMUs: input u, output y,
 * parameters k and x0. One of these, chosen by -D at build time (tests/oracle/fmus.py):
 *
 *   GAIN        y = k*u                        direct feedthrough, no state
 *   INTEGRATOR  y = x, x += h*u (Euler)        state, no feedthrough
 *   DELAY       y = u at the last step's start (x0 before the first step)
 *   FTSTATE     y = x + k*u, x += h*u          feedthrough and state
 *
 * The state starts at x0 when the FMU leaves initialization mode. Like the 20-sim FMU of
 * issue 23, fmi2SetupExperiment resets x0 to its start value: an x0 set before it is lost, one
 * set in initialization mode (where libcosim and docs/wiring.md set start values) counts.
 * With -DFIXED_STEP the FMU declares canHandleVariableCommunicationStepSize="false" and fails
 * a step whose size differs from its first. */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define OWN_SETUP_EXPERIMENT
#include "fmi2_common.h"

enum { VR_U = 0, VR_Y = 1, VR_K = 2, VR_X0 = 3 };
#define X0_START 0.0

typedef struct { double u, y, k, x0, x, first_h; int initializing, stepped; } Block;

static void refresh(Block *b) {
    if (b->initializing) b->x = b->x0;
#if defined(GAIN)
    b->y = b->k * b->u;
#elif defined(INTEGRATOR)
    b->y = b->x;
#elif defined(DELAY)
    if (!b->stepped) b->y = b->x0;
#elif defined(FTSTATE)
    b->y = b->x + b->k * b->u;
#else
#error "define GAIN, INTEGRATOR, DELAY or FTSTATE"
#endif
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)guid; (void)resources; (void)cb; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Block *b = calloc(1, sizeof(Block));
    if (b) { b->k = 1.0; b->x0 = X0_START; }
    return b;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
    (void)tolDef; (void)tol; (void)start; (void)stopDef; (void)stop;
    Block *b = (Block *)c;
    b->x0 = X0_START;
    b->initializing = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Block *b = (Block *)c;
    refresh(b);
    b->initializing = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Block *b = (Block *)c;
    refresh(b);
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_U: v[i] = b->u; break;
        case VR_Y: v[i] = b->y; break;
        case VR_K: v[i] = b->k; break;
        case VR_X0: v[i] = b->x0; break;
        default: return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Block *b = (Block *)c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_U: b->u = v[i]; break;
        case VR_K: b->k = v[i]; break;
        case VR_X0: b->x0 = v[i]; break;
        default: return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    (void)t; (void)noSetPrior;
    Block *b = (Block *)c;
#ifdef FIXED_STEP
    if (b->stepped && h != b->first_h) return fmi2Error;
#endif
    if (!b->stepped) b->first_h = h;
    b->stepped = 1;
#if defined(DELAY)
    b->y = b->u;
#else
    b->x += h * b->u;
#endif
    return fmi2OK;
}
