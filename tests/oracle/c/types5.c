/* The oracle's FMU with an input and an output of each of the five FMI 2.0 types:
 *
 *   r_out = k * r_in           b_out = !b_in          s_out = label + s_in    (direct feedthrough)
 *   i_out = i_in + 1           e_out = e_in           (sampled at each step's start, 0 and mode before)
 *
 * so a cycle through i or e is no algebraic loop. s_out is cut at 255 characters. */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define OWN_DISCRETE_AND_STATUS
#include "fmi2_common.h"

enum { VR_R_IN, VR_I_IN, VR_B_IN, VR_S_IN, VR_E_IN, VR_R_OUT, VR_I_OUT, VR_B_OUT, VR_S_OUT, VR_E_OUT,
       VR_K, VR_LABEL, VR_MODE };
enum { TEXT = 256 };

typedef struct {
    double r_in, k;
    int i_in, b_in, e_in, i_out, e_out, mode, stepped;
    char s_in[TEXT], label[TEXT], s_out[2 * TEXT];
} Types;

static void refresh(Types *m) {
    if (!m->stepped) m->e_out = m->mode;
    strcpy(m->s_out, m->label);
    strcat(m->s_out, m->s_in);
    m->s_out[TEXT - 1] = '\0';
}

static fmi2Status copy_text(char *to, fmi2String from) {
    if (!from || strlen(from) >= TEXT) return fmi2Error;
    strcpy(to, from);
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)guid; (void)resources; (void)cb; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Types *m = calloc(1, sizeof(Types));
    if (!m) return NULL;
    m->k = 2.0;
    m->e_in = m->mode = 1;
    strcpy(m->label, ">");
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { refresh((Types *)c); return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

#define SWITCH_VALUES(CASES) \
    Types *m = (Types *)c; \
    for (size_t i = 0; i < n; i++) { switch (vr[i]) { CASES default: return fmi2Error; } } \
    return fmi2OK;

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    SWITCH_VALUES(case VR_R_IN: v[i] = m->r_in; break; case VR_R_OUT: v[i] = m->k * m->r_in; break;
                  case VR_K: v[i] = m->k; break;)
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    SWITCH_VALUES(case VR_R_IN: m->r_in = v[i]; break; case VR_K: m->k = v[i]; break;)
}

/* Integer and Enumeration variables share fmi2GetInteger and fmi2SetInteger */
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    refresh((Types *)c);
    SWITCH_VALUES(case VR_I_IN: v[i] = m->i_in; break; case VR_I_OUT: v[i] = m->i_out; break;
                  case VR_E_IN: v[i] = m->e_in; break; case VR_E_OUT: v[i] = m->e_out; break;
                  case VR_MODE: v[i] = m->mode; break;)
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    SWITCH_VALUES(case VR_I_IN: m->i_in = v[i]; break; case VR_E_IN: m->e_in = v[i]; break;
                  case VR_MODE: m->mode = v[i]; break;)
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    SWITCH_VALUES(case VR_B_IN: v[i] = m->b_in; break; case VR_B_OUT: v[i] = !m->b_in; break;)
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    SWITCH_VALUES(case VR_B_IN: m->b_in = v[i] != fmi2False; break;)
}

/* the returned pointers stay valid until the next call, as the standard allows (FMI 2.0, 2.1.7) */
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    refresh((Types *)c);
    SWITCH_VALUES(case VR_S_IN: v[i] = m->s_in; break; case VR_S_OUT: v[i] = m->s_out; break;
                  case VR_LABEL: v[i] = m->label; break;)
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    SWITCH_VALUES(case VR_S_IN: if (copy_text(m->s_in, v[i])) return fmi2Error; break;
                  case VR_LABEL: if (copy_text(m->label, v[i])) return fmi2Error; break;)
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    (void)t; (void)h; (void)noSetPrior;
    Types *m = (Types *)c;
    m->i_out = m->i_in + 1;
    m->e_out = m->e_in;
    m->stepped = 1;
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) UNSUPPORTED()
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) UNSUPPORTED()
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) UNSUPPORTED()
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) UNSUPPORTED()
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) UNSUPPORTED()
