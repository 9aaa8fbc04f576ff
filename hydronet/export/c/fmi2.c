/* FMI 2.0 interface (model exchange and co-simulation) of a hydronet network model.
 * Included after model.c and hn_core.h; HN_CS (1 co-simulation, 0 model exchange) is the
 * interface type the modelDescription declares, the one fmi2Instantiate accepts. */

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;
    fmi2Boolean nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

typedef struct {
    hn_instance m;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    fmi2CallbackFreeMemory release;
} hn_fmi2;

/* the logger takes a format: the message goes as one, its '%' doubled, so that a logger
 * that formats and one that does not both show it as it is */
static void hn_fmi2_log(void *env, const char *instance, int status, const char *category, const char *message) {
    hn_fmi2 *c = (hn_fmi2 *)env;
    char text[1100];
    size_t i, j = 0;
    for (i = 0; message[i] && j < sizeof text - 2; i++) {
        if (message[i] == '%') text[j++] = '%';
        text[j++] = message[i];
    }
    text[j] = 0;
    if (c->logger) c->logger(c->env, instance, (fmi2Status)status, category, text);
}

#define M(c) (&((hn_fmi2 *)(c))->m)
#define NOT_SUPPORTED(what) do { hn_say(M(c), 3, "logStatusError", what " is not supported by this FMU"); return fmi2Error; } while (0)

HN_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
HN_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

HN_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                        fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                        fmi2Boolean visible, fmi2Boolean loggingOn) {
    hn_fmi2 *c;
    (void)fmuResourceLocation; (void)visible;
    if ((fmuType == fmi2CoSimulation) != HN_CS) {
        if (functions && functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              HN_CS ? "this FMU is for co-simulation only" : "this FMU is for model exchange only");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, HN_GUID) != 0) {
        if (functions && functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "the GUID %s is not this FMU's (%s)", fmuGUID ? fmuGUID : "(none)", HN_GUID);
        return NULL;
    }
    c = (hn_fmi2 *)(functions && functions->allocateMemory ? functions->allocateMemory(1, sizeof(hn_fmi2))
                                                           : calloc(1, sizeof(hn_fmi2)));
    if (!c) return NULL;
    memset(c, 0, sizeof *c);
    c->release = functions && functions->allocateMemory ? functions->freeMemory : NULL;
    c->logger = functions ? functions->logger : NULL;
    snprintf(c->m.name, sizeof c->m.name, "%s", instanceName ? instanceName : "hydronet");
    c->m.cs = fmuType == fmi2CoSimulation;
    c->env = functions ? functions->componentEnvironment : NULL;
    c->m.env = c;   /* hn_say hands the hn_fmi2 to hn_fmi2_log */
    c->m.log = hn_fmi2_log;
    c->m.logging = loggingOn;
    hn_reset(&c->m);
    return c;
}

HN_EXPORT void fmi2FreeInstance(fmi2Component c) {
    hn_fmi2 *f = (hn_fmi2 *)c;
    if (!f) return;
    if (f->release) f->release(f); else free(f);
}

HN_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String categories[]) {
    (void)n; (void)categories; M(c)->logging = loggingOn; return fmi2OK;
}

HN_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                         fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)stopTimeDefined; (void)stopTime;
    M(c)->time = startTime;
    if (toleranceDefined && M(c)->cs && tolerance >= 1e-14 && tolerance <= 0.1) M(c)->v[HN_S0] = tolerance;
    return fmi2OK;
}

HN_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    if (hn_phase(M(c), HN_INSTANTIATED, HN_INSTANTIATED, "fmi2EnterInitializationMode")) return fmi2Error;
    M(c)->phase = HN_INITIALISING;
    hn_initialise(M(c));
    return fmi2OK;
}

HN_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    if (hn_phase(M(c), HN_INITIALISING, HN_INITIALISING, "fmi2ExitInitializationMode")) return fmi2Error;
    hn_update(M(c));
    M(c)->phase = HN_RUNNING;
    return fmi2OK;
}

HN_EXPORT fmi2Status fmi2Terminate(fmi2Component c) { M(c)->phase = HN_TERMINATED; return fmi2OK; }

HN_EXPORT fmi2Status fmi2Reset(fmi2Component c) { hn_reset(M(c)); return fmi2OK; }

HN_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return (fmi2Status)hn_get(M(c), vr, nvr, value);
}

HN_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return (fmi2Status)hn_set(M(c), vr, nvr, value);
}

HN_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("an Integer variable"); return fmi2OK; }
HN_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("a Boolean variable"); return fmi2OK; }
HN_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("a String variable"); return fmi2OK; }
HN_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("an Integer variable"); return fmi2OK; }
HN_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("a Boolean variable"); return fmi2OK; }
HN_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)vr; (void)value; if (nvr) NOT_SUPPORTED("a String variable"); return fmi2OK; }

HN_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; NOT_SUPPORTED("getting the FMU state"); }
HN_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; NOT_SUPPORTED("setting the FMU state"); }
HN_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; NOT_SUPPORTED("freeing an FMU state"); }
HN_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)s; (void)n; NOT_SUPPORTED("serialising the FMU state"); }
HN_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)s; (void)b; (void)n; NOT_SUPPORTED("serialising the FMU state"); }
HN_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)s; (void)b; (void)n; NOT_SUPPORTED("serialising the FMU state"); }
HN_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                  const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz; NOT_SUPPORTED("a directional derivative");
}

/* ---- model exchange */
HN_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
HN_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    (void)c;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}
HN_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
HN_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                 fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    hn_instance *m = M(c);
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    if (hn_step_fault(m)) { *terminateSimulation = fmi2True; return fmi2Error; }
    return fmi2OK;
}
HN_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    if (hn_phase(M(c), HN_INITIALISING, HN_RUNNING, "fmi2SetTime")) return fmi2Error;
    M(c)->time = time; M(c)->dirty = 1; return fmi2OK;
}
HN_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    return (fmi2Status)hn_set_states(M(c), x, nx, "fmi2SetContinuousStates");
}
HN_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    return (fmi2Status)hn_get_derivatives(M(c), dx, nx, "fmi2GetDerivatives");
}
HN_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) { (void)c; (void)z; (void)nz; return fmi2OK; }
HN_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    return (fmi2Status)hn_get_states(M(c), x, nx);
}
HN_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    return (fmi2Status)hn_get_nominals(M(c), x_nominal, nx);
}

/* ---- co-simulation */
HN_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                 const fmi2Integer order[], const fmi2Real value[]) {
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (vr[i] < HN_U0 || vr[i] >= HN_U0 + HN_NU || order[i] != 1 || !isfinite(value[i])) {
            hn_say(M(c), 3, "logStatusError", "only first derivatives of the inputs can be set (variable %u, order %d)", vr[i], order[i]);
            return fmi2Error;
        }
    }
    for (i = 0; i < nvr; i++) {
        M(c)->du[vr[i] - HN_U0] = value[i];
        M(c)->du_set[vr[i] - HN_U0] = 1;
    }
    return fmi2OK;
}
HN_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                  const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)order; (void)value; if (nvr) NOT_SUPPORTED("an output derivative"); return fmi2OK;
}
HN_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                                fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint) {
    hn_instance *m = M(c);
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (hn_phase(m, HN_RUNNING, HN_RUNNING, "fmi2DoStep")) return fmi2Error;
    if (!(communicationStepSize > 0) || !isfinite(communicationStepSize)) {
        hn_say(m, 3, "logStatusError", "the communication step %g s must be positive", communicationStepSize);
        return fmi2Error;
    }
    m->time = currentCommunicationPoint;
    /* a fault ends the run inside the step: Discard, with the last accepted time and
     * fmi2Terminated for the master to read */
    if (hn_advance(m, communicationStepSize)) { m->phase = HN_FAILED; hn_update(m); return fmi2Discard; }
    /* the outputs follow when asked for (hn_get) */
    return fmi2OK;
}
HN_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { NOT_SUPPORTED("cancelling a step"); }
HN_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) { (void)s; (void)value; NOT_SUPPORTED("fmi2GetStatus"); }
HN_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    if (s == fmi2LastSuccessfulTime) { *value = M(c)->time; return fmi2OK; }   /* after a Discard */
    NOT_SUPPORTED("this status");
}
HN_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) { (void)s; (void)value; NOT_SUPPORTED("fmi2GetIntegerStatus"); }
HN_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    if (s == fmi2Terminated) { *value = M(c)->phase == HN_FAILED; return fmi2OK; }
    NOT_SUPPORTED("this status");
}
HN_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) { (void)s; (void)value; NOT_SUPPORTED("fmi2GetStringStatus"); }
