/* FMI 3.0 interface (model exchange and co-simulation) of a hydronet network model.
 * Included after model.c and hn_core.h. Only Float64 variables exist; the other types'
 * getters and setters accept empty requests and refuse any other. */
#include <stdbool.h>
#include <stdint.h>

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged } fmi3IntervalQualifier;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent } fmi3DependencyKind;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean, fmi3Boolean *, fmi3Float64 *);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

typedef struct { hn_instance m; fmi3LogMessageCallback log; fmi3InstanceEnvironment env; } hn_fmi3;

static void hn_fmi3_log(void *env, const char *instance, int status, const char *category, const char *message) {
    hn_fmi3 *c = (hn_fmi3 *)env;
    (void)instance;
    if (c->log) c->log(c->env, (fmi3Status)status, category, message);
}

#define M(c) (&((hn_fmi3 *)(c))->m)
#define REFUSE(what) do { hn_say(M(c), 3, "logStatusError", what " is not supported by this FMU"); return fmi3Error; } while (0)

HN_EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

static fmi3Instance hn_fmi3_new(fmi3String name, fmi3String token, int cs, fmi3Boolean loggingOn,
                                fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    hn_fmi3 *c;
    if (cs != HN_CS) {
        if (log) log(env, fmi3Error, "logStatusError", HN_CS ? "this FMU is for co-simulation only"
                                                             : "this FMU is for model exchange only");
        return NULL;
    }
    if (!token || strcmp(token, HN_GUID) != 0) {
        if (log) log(env, fmi3Error, "logStatusError", "the instantiation token is not this FMU's");
        return NULL;
    }
    c = (hn_fmi3 *)calloc(1, sizeof(hn_fmi3));
    if (!c) return NULL;
    c->log = log;
    c->env = env;
    snprintf(c->m.name, sizeof c->m.name, "%s", name ? name : "hydronet");
    c->m.cs = cs;
    c->m.env = c;
    c->m.log = hn_fmi3_log;
    c->m.logging = loggingOn;
    hn_reset(&c->m);
    return c;
}

HN_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
        fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
        fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage) {
    (void)resourcePath; (void)visible;
    return hn_fmi3_new(instanceName, instantiationToken, 0, loggingOn, instanceEnvironment, logMessage);
}

HN_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
        fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
        fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
        size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath; (void)visible; (void)eventModeUsed; (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables; (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    return hn_fmi3_new(instanceName, instantiationToken, 1, loggingOn, instanceEnvironment, logMessage);
}

HN_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
        fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
        fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError", "scheduled execution is not supported by this FMU");
    return NULL;
}

HN_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference, fmi3Float64 activationTime) {
    (void)clockReference; (void)activationTime; REFUSE("scheduled execution");
}

HN_EXPORT void fmi3FreeInstance(fmi3Instance c) { free(c); }

HN_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t n, const fmi3String categories[]) {
    (void)n; (void)categories; M(c)->logging = loggingOn; return fmi3OK;
}

HN_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
        fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)stopTimeDefined; (void)stopTime;
    if (hn_phase(M(c), HN_INSTANTIATED, HN_INSTANTIATED, "fmi3EnterInitializationMode")) return fmi3Error;
    M(c)->time = startTime;
    if (toleranceDefined && M(c)->cs && tolerance >= 1e-14 && tolerance <= 0.1) M(c)->v[HN_S0] = tolerance;
    M(c)->phase = HN_INITIALISING;
    hn_initialise(M(c));
    return fmi3OK;
}
HN_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    if (hn_phase(M(c), HN_INITIALISING, HN_INITIALISING, "fmi3ExitInitializationMode")) return fmi3Error;
    hn_update(M(c)); M(c)->phase = HN_RUNNING; return fmi3OK;
}
HN_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { (void)c; return fmi3OK; }
HN_EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { M(c)->phase = HN_TERMINATED; return fmi3OK; }
HN_EXPORT fmi3Status fmi3Reset(fmi3Instance c) { hn_reset(M(c)); return fmi3OK; }

HN_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[], size_t nValues) {
    if (nValues != nvr) REFUSE("an array variable");
    return (fmi3Status)hn_get(M(c), vr, nvr, values);
}
HN_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[], size_t nValues) {
    if (nValues != nvr) REFUSE("an array variable");
    return (fmi3Status)hn_set(M(c), vr, nvr, values);
}

#define HN_NO_TYPE(T, CT) \
HN_EXPORT fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, CT values[], size_t nValues) { \
    (void)vr; (void)values; (void)nValues; if (nvr) REFUSE("a " #T " variable"); return fmi3OK; } \
HN_EXPORT fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const CT values[], size_t nValues) { \
    (void)vr; (void)values; (void)nValues; if (nvr) REFUSE("a " #T " variable"); return fmi3OK; }
HN_NO_TYPE(Float32, fmi3Float32)
HN_NO_TYPE(Int8, fmi3Int8)
HN_NO_TYPE(UInt8, fmi3UInt8)
HN_NO_TYPE(Int16, fmi3Int16)
HN_NO_TYPE(UInt16, fmi3UInt16)
HN_NO_TYPE(Int32, fmi3Int32)
HN_NO_TYPE(UInt32, fmi3UInt32)
HN_NO_TYPE(Int64, fmi3Int64)
HN_NO_TYPE(UInt64, fmi3UInt64)
HN_NO_TYPE(Boolean, fmi3Boolean)
HN_NO_TYPE(String, fmi3String)

HN_EXPORT fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t sizes[], fmi3Binary values[], size_t nValues) {
    (void)vr; (void)sizes; (void)values; (void)nValues; if (nvr) REFUSE("a Binary variable"); return fmi3OK; }
HN_EXPORT fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[], const fmi3Binary values[], size_t nValues) {
    (void)vr; (void)sizes; (void)values; (void)nValues; if (nvr) REFUSE("a Binary variable"); return fmi3OK; }
HN_EXPORT fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)vr; (void)values; if (nvr) REFUSE("a Clock"); return fmi3OK; }
HN_EXPORT fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)vr; (void)values; if (nvr) REFUSE("a Clock"); return fmi3OK; }

HN_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference vr, size_t *n) { (void)vr; (void)n; REFUSE("asking for dependencies (they are in modelDescription.xml)"); }
HN_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
        fmi3ValueReference independents[], size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[], size_t n) {
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)n;
    REFUSE("asking for dependencies (they are in modelDescription.xml)"); }
HN_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *s) { (void)s; REFUSE("getting the FMU state"); }
HN_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState s) { (void)s; REFUSE("setting the FMU state"); }
HN_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *s) { (void)s; REFUSE("freeing an FMU state"); }
HN_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t *n) { (void)s; (void)n; REFUSE("serialising the FMU state"); }
HN_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte b[], size_t n) { (void)s; (void)b; (void)n; REFUSE("serialising the FMU state"); }
HN_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte b[], size_t n, fmi3FMUState *s) { (void)s; (void)b; (void)n; REFUSE("serialising the FMU state"); }
HN_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu, const fmi3ValueReference k[], size_t nk,
        const fmi3Float64 seed[], size_t ns, fmi3Float64 sensitivity[], size_t nsens) {
    (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)ns; (void)sensitivity; (void)nsens; REFUSE("a directional derivative"); }
HN_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu, const fmi3ValueReference k[], size_t nk,
        const fmi3Float64 seed[], size_t ns, fmi3Float64 sensitivity[], size_t nsens) {
    (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)ns; (void)sensitivity; (void)nsens; REFUSE("an adjoint derivative"); }
HN_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { REFUSE("configuration mode"); }
HN_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) { REFUSE("configuration mode"); }
HN_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 i[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)nvr; (void)i; (void)q; REFUSE("a clock interval"); }
HN_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 a[], fmi3UInt64 b[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)nvr; (void)a; (void)b; (void)q; REFUSE("a clock interval"); }
HN_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 s[]) {
    (void)vr; (void)nvr; (void)s; REFUSE("a clock shift"); }
HN_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 a[], fmi3UInt64 b[]) {
    (void)vr; (void)nvr; (void)a; (void)b; REFUSE("a clock shift"); }
HN_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 i[]) {
    (void)vr; (void)nvr; (void)i; REFUSE("a clock interval"); }
HN_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 a[], const fmi3UInt64 b[]) {
    (void)vr; (void)nvr; (void)a; (void)b; REFUSE("a clock interval"); }
HN_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 s[]) {
    (void)vr; (void)nvr; (void)s; REFUSE("a clock shift"); }
HN_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 a[], const fmi3UInt64 b[]) {
    (void)vr; (void)nvr; (void)a; (void)b; REFUSE("a clock shift"); }
HN_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { (void)c; return fmi3OK; }
HN_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
        fmi3Boolean *nominalsOfContinuousStatesChanged, fmi3Boolean *valuesOfContinuousStatesChanged,
        fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime) {
    (void)c;
    *discreteStatesNeedUpdate = false; *terminateSimulation = false; *nominalsOfContinuousStatesChanged = false;
    *valuesOfContinuousStatesChanged = false; *nextEventTimeDefined = false; *nextEventTime = 0.0;
    return fmi3OK;
}

/* ---- model exchange */
HN_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { (void)c; return fmi3OK; }
HN_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
        fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    hn_instance *m = M(c);
    (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = false;
    *terminateSimulation = false;
    if (hn_step_fault(m)) { *terminateSimulation = true; return fmi3Error; }
    return fmi3OK;
}
HN_EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) {
    if (hn_phase(M(c), HN_INITIALISING, HN_RUNNING, "fmi3SetTime")) return fmi3Error;
    M(c)->time = time; M(c)->dirty = 1; return fmi3OK;
}
HN_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
    return (fmi3Status)hn_set_states(M(c), x, nx, "fmi3SetContinuousStates");
}
HN_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx) {
    return (fmi3Status)hn_get_derivatives(M(c), dx, nx, "fmi3GetContinuousStateDerivatives");
}
HN_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz) { (void)c; (void)z; (void)nz; return fmi3OK; }
HN_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    return (fmi3Status)hn_get_states(M(c), x, nx);
}
HN_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t nx) {
    return (fmi3Status)hn_get_nominals(M(c), nominals, nx);
}
HN_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) { (void)c; *n = 0; return fmi3OK; }
HN_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) { (void)c; *n = HN_NX; return fmi3OK; }

/* ---- co-simulation: over a communication step the inputs follow the slope from the
 * previous communication point (solver.input_extrapolation = 1) or are held */
HN_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance c) { (void)c; return fmi3OK; }
HN_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 order[],
        fmi3Float64 values[], size_t nValues) {
    (void)vr; (void)order; (void)values; (void)nValues; if (nvr) REFUSE("an output derivative"); return fmi3OK; }
HN_EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
        fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
        fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    hn_instance *m = M(c);
    (void)noSetFMUStatePriorToCurrentPoint;
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    if (m->phase == HN_FAILED) *terminateSimulation = true;
    if (hn_phase(m, HN_RUNNING, HN_RUNNING, "fmi3DoStep")) { *lastSuccessfulTime = m->time; return fmi3Error; }
    if (!(communicationStepSize > 0) || !isfinite(communicationStepSize)) {
        *lastSuccessfulTime = m->time;
        hn_say(m, 3, "logStatusError", "the communication step %g s must be positive", communicationStepSize);
        return fmi3Error;
    }
    m->time = currentCommunicationPoint;
    if (hn_advance(m, communicationStepSize)) {   /* a fault inside the step: Discard */
        m->phase = HN_FAILED; hn_update(m);
        *terminateSimulation = true; *lastSuccessfulTime = m->time; return fmi3Discard;
    }
    /* the outputs follow when asked for (hn_get) */
    *lastSuccessfulTime = m->time;
    return fmi3OK;
}
