/*
 * Leak-check harness for Mooring.fmu: dlopens the FMU's shared library the way a host does and
 * runs
 *   N instantiate/free cycles (every cycle also a refused instantiate with a wrong GUID, every
 *     50th cycle a full life cycle: setup, initialization, 3 steps, getters, terminate, on the
 *     two models in turn), and
 *   M FMU-state cycles on one initialised instance per model: fmi2GetFMUstate (new, then
 *     overwritten), fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
 *     fmi2DeSerializeFMUstate, fmi2SetFMUstate, a step, fmi2SetFMUstate back, fmi2FreeFMUstate
 *     of both; every 10th cycle also fmi2DeSerializeFMUstate of corrupted and of truncated
 *     bytes (must be refused with fmi2Error), then a restart from a good state.
 * Run it under valgrind (tests/leak/run.sh): any definitely-lost byte fails the run.
 *
 * usage: leak_check <Mooring.so> <resource-uri> <guid> <N> <M>
 * exit status: 0 when every call returned what it must, 1 otherwise.
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

static fmi2InstantiateTYPE *Instantiate;
static fmi2FreeInstanceTYPE *FreeInstance;
static fmi2SetupExperimentTYPE *SetupExperiment;
static fmi2EnterInitializationModeTYPE *EnterInit;
static fmi2ExitInitializationModeTYPE *ExitInit;
static fmi2TerminateTYPE *Terminate;
static fmi2ResetTYPE *Reset;
static fmi2GetRealTYPE *GetReal;
static fmi2SetRealTYPE *SetReal;
static fmi2SetIntegerTYPE *SetInteger;
static fmi2DoStepTYPE *DoStep;
static fmi2GetFMUstateTYPE *GetFMUstate;
static fmi2SetFMUstateTYPE *SetFMUstate;
static fmi2FreeFMUstateTYPE *FreeFMUstate;
static fmi2SerializedFMUstateSizeTYPE *SerializedSize;
static fmi2SerializeFMUstateTYPE *Serialize;
static fmi2DeSerializeFMUstateTYPE *DeSerialize;

static unsigned long n_log;       /* messages logged */
static int verbose;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    n_log++;
    if (verbose) {
        va_list ap;
        va_start(ap, message);
        fprintf(stderr, "[%s %d %s] ", name ? name : "?", (int)status, category ? category : "?");
        vfprintf(stderr, message, ap);
        fputc('\n', stderr);
        va_end(ap);
    }
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static int failures;
#define CHECK(cond, ...)                                                                      \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            failures++;                                                                       \
            if (failures <= 20) {                                                             \
                fprintf(stderr, "leak_check: line %d: ", __LINE__);                           \
                fprintf(stderr, __VA_ARGS__);                                                 \
                fputc('\n', stderr);                                                          \
            }                                                                                 \
        }                                                                                     \
    } while (0)

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) {
        fprintf(stderr, "leak_check: symbol %s missing: %s\n", name, dlerror());
        exit(2);
    }
    return p;
}

static const fmi2ValueReference VR_X = 0, VR_V = 1, VR_A = 2, VR_FX = 3, VR_MODEL = 10;

/* Setup, initialise `model` (1 or 2) at x0, leave it in stepComplete. */
static int initialise(fmi2Component c, int model, double x0) {
    fmi2ValueReference vrs[3] = {VR_X, VR_V, VR_A};
    double in[3] = {x0, 0.0, 0.0};
    if (SetInteger(c, &VR_MODEL, 1, &model) != fmi2OK) return 0;
    if (SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK) return 0;
    if (EnterInit(c) != fmi2OK) return 0;
    if (SetReal(c, vrs, 3, in) != fmi2OK) return 0;
    if (ExitInit(c) != fmi2OK) return 0;
    return 1;
}

static int step(fmi2Component c, double *t, double x, double v) {
    fmi2ValueReference vrs[2] = {VR_X, VR_V};
    double in[2] = {x, v}, fx = 0.0;
    if (SetReal(c, vrs, 2, in) != fmi2OK) return 0;
    if (DoStep(c, *t, 0.05, fmi2True) != fmi2OK) return 0;
    *t += 0.05;
    if (GetReal(c, &VR_FX, 1, &fx) != fmi2OK) return 0;
    return fx == fx; /* not NaN */
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s <Mooring.so> <resource-uri> <guid> <N> <M>\n", argv[0]);
        return 2;
    }
    const char *so = argv[1], *uri = argv[2], *guid = argv[3];
    long n = atol(argv[4]), m = atol(argv[5]);
    verbose = getenv("LEAK_CHECK_VERBOSE") != NULL;

    void *lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "leak_check: cannot load %s: %s\n", so, dlerror());
        return 2;
    }
    Instantiate = (fmi2InstantiateTYPE *)sym(lib, "fmi2Instantiate");
    FreeInstance = (fmi2FreeInstanceTYPE *)sym(lib, "fmi2FreeInstance");
    SetupExperiment = (fmi2SetupExperimentTYPE *)sym(lib, "fmi2SetupExperiment");
    EnterInit = (fmi2EnterInitializationModeTYPE *)sym(lib, "fmi2EnterInitializationMode");
    ExitInit = (fmi2ExitInitializationModeTYPE *)sym(lib, "fmi2ExitInitializationMode");
    Terminate = (fmi2TerminateTYPE *)sym(lib, "fmi2Terminate");
    Reset = (fmi2ResetTYPE *)sym(lib, "fmi2Reset");
    GetReal = (fmi2GetRealTYPE *)sym(lib, "fmi2GetReal");
    SetReal = (fmi2SetRealTYPE *)sym(lib, "fmi2SetReal");
    SetInteger = (fmi2SetIntegerTYPE *)sym(lib, "fmi2SetInteger");
    DoStep = (fmi2DoStepTYPE *)sym(lib, "fmi2DoStep");
    GetFMUstate = (fmi2GetFMUstateTYPE *)sym(lib, "fmi2GetFMUstate");
    SetFMUstate = (fmi2SetFMUstateTYPE *)sym(lib, "fmi2SetFMUstate");
    FreeFMUstate = (fmi2FreeFMUstateTYPE *)sym(lib, "fmi2FreeFMUstate");
    SerializedSize = (fmi2SerializedFMUstateSizeTYPE *)sym(lib, "fmi2SerializedFMUstateSize");
    Serialize = (fmi2SerializeFMUstateTYPE *)sym(lib, "fmi2SerializeFMUstate");
    DeSerialize = (fmi2DeSerializeFMUstateTYPE *)sym(lib, "fmi2DeSerializeFMUstate");

    /* --- N instantiate/free cycles --------------------------------------------------- */
    long lifecycles = 0, refused = 0;
    for (long i = 0; i < n; i++) {
        fmi2Component c = Instantiate("leak", fmi2CoSimulation, guid, uri, &callbacks,
                                      fmi2False, fmi2False);
        CHECK(c != NULL, "cycle %ld: fmi2Instantiate returned NULL", i);
        if (!c) break;
        if (i % 50 == 0) {
            int model = 1 + (int)((i / 50) % 2);
            double t = 0.0;
            CHECK(initialise(c, model, 1.0), "cycle %ld: initialisation of model %d", i, model);
            for (int k = 0; k < 3; k++)
                CHECK(step(c, &t, 1.0 + 0.01 * k, 0.2), "cycle %ld: step %d", i, k);
            CHECK(Terminate(c) == fmi2OK, "cycle %ld: fmi2Terminate", i);
            lifecycles++;
        }
        FreeInstance(c);
        /* A refused instantiation must free what it allocated, too. */
        fmi2Component bad = Instantiate("leak-bad", fmi2CoSimulation, "{not-the-guid}", uri,
                                        &callbacks, fmi2False, fmi2False);
        CHECK(bad == NULL, "cycle %ld: wrong GUID accepted", i);
        if (bad) FreeInstance(bad);
        else refused++;
    }

    /* --- M FMU-state cycles, half on each model ----------------------------------------- */
    long state_cycles = 0, bad_states = 0;
    for (int model = 1; model <= 2; model++) {
        fmi2Component c = Instantiate("leak-state", fmi2CoSimulation, guid, uri, &callbacks,
                                      fmi2False, fmi2False);
        CHECK(c != NULL, "state: fmi2Instantiate returned NULL");
        if (!c) break;
        double t = 0.0;
        CHECK(initialise(c, model, 0.5), "state: initialisation of model %d", model);
        CHECK(step(c, &t, 0.5, 0.1), "state: first step, model %d", model);
        long cycles = model == 1 ? m / 2 : m - m / 2;
        for (long i = 0; i < cycles; i++) {
            fmi2FMUstate s = NULL, s2 = NULL;
            size_t size = 0;
            CHECK(GetFMUstate(c, &s) == fmi2OK && s, "state %ld: fmi2GetFMUstate", i);
            CHECK(GetFMUstate(c, &s) == fmi2OK, "state %ld: fmi2GetFMUstate overwrite", i);
            CHECK(SerializedSize(c, s, &size) == fmi2OK && size > 0, "state %ld: size", i);
            char *buf = malloc(size ? size : 1);
            CHECK(Serialize(c, s, buf, size) == fmi2OK, "state %ld: serialize", i);
            CHECK(DeSerialize(c, buf, size, &s2) == fmi2OK && s2, "state %ld: deserialize", i);
            CHECK(SetFMUstate(c, s2) == fmi2OK, "state %ld: fmi2SetFMUstate", i);
            CHECK(step(c, &t, 0.5, 0.1), "state %ld: step after restore", i);
            CHECK(SetFMUstate(c, s) == fmi2OK, "state %ld: fmi2SetFMUstate back", i);
            t -= 0.05; /* s was taken one step earlier */
            if (i % 10 == 0) {
                /* Corrupted bytes are refused (fmi2Error), allocate nothing that stays. */
                fmi2FMUstate s3 = NULL;
                buf[size / 2] ^= 0x5a;
                CHECK(DeSerialize(c, buf, size, &s3) == fmi2Error && s3 == NULL,
                      "state %ld: corrupted state accepted", i);
                CHECK(DeSerialize(c, buf, size / 2, &s3) == fmi2Error && s3 == NULL,
                      "state %ld: truncated state accepted", i);
                /* After fmi2Error, fmi2SetFMUstate of a good state restarts the simulation. */
                CHECK(SetFMUstate(c, s) == fmi2OK, "state %ld: restart from state", i);
                bad_states++;
            }
            free(buf);
            CHECK(FreeFMUstate(c, &s) == fmi2OK && s == NULL, "state %ld: free", i);
            CHECK(FreeFMUstate(c, &s2) == fmi2OK && s2 == NULL, "state %ld: free 2", i);
            state_cycles++;
        }
        /* A state left allocated at fmi2FreeInstance is the host's leak, not ours: free it. */
        CHECK(Reset(c) == fmi2OK, "state: fmi2Reset");
        FreeInstance(c);
    }

    printf("leak_check: %ld instantiate/free cycles (%ld full life cycles, %ld refused "
           "instantiations), %ld state cycles (%ld with corrupted bytes), %lu log messages, "
           "%d failures\n",
           n, lifecycles, refused, state_cycles, bad_states, n_log, failures);
    if (getenv("LEAK_CHECK_DLCLOSE")) dlclose(lib);
    return failures ? 1 : 0;
}
