/* A minimal FMI 2.0 co-simulation host (C, one process) for tests/test_fmu.py: runs the
   fullcar FMU as a non-Python tool would. Usage:
   FULLCAR_LIBPYTHON=/path/libpython3.x.so host LIB.so RESOURCE_URI GUID VR_SWA VR_YAW_RATE
   VR_Y SWA NSTEPS
   Scenario: instance A alone; A reset and again; A and B (input -SWA/2) stepped in turn;
   B reset and alone. Prints one line per step and run: "RUN k yaw_rate y". */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%s %d %s] ", name, (int)status, category);
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static fmi2InstantiateTYPE *inst_;
static fmi2SetupExperimentTYPE *setup_;
static fmi2EnterInitializationModeTYPE *enter_;
static fmi2ExitInitializationModeTYPE *exit_;
static fmi2SetRealTYPE *setr_;
static fmi2GetRealTYPE *getr_;
static fmi2DoStepTYPE *step_;
static fmi2ResetTYPE *reset_;
static fmi2FreeInstanceTYPE *free_;

static void start(fmi2Component c) {
    if (setup_(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) > fmi2Warning ||
        enter_(c) > fmi2Warning || exit_(c) > fmi2Warning) {
        fprintf(stderr, "initialisation failed\n");
        exit(3);
    }
}

static void run(const char *tag, fmi2Component *cs, const double *swa, int nc, int n,
                const fmi2ValueReference *vr) {
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < nc; j++) {
            double u = k >= 20 ? swa[j] : 0.0, out[2];
            setr_(cs[j], &vr[0], 1, &u);
            if (step_(cs[j], k * 0.005, 0.005, fmi2True) > fmi2Warning) {
                fprintf(stderr, "doStep failed\n");
                exit(4);
            }
            getr_(cs[j], &vr[1], 2, out);
            printf("%s%c %d %.17g %.17g\n", tag, 'A' + j, k, out[0], out[1]);
        }
    }
    fflush(stdout);
}

int main(int argc, char **argv) {
    if (argc != 9) return 2;
    /* pythonfmu's library takes the Python C API from the process: load libpython first */
    const char *py = getenv("FULLCAR_LIBPYTHON");
    if (py && !dlopen(py, RTLD_NOW | RTLD_GLOBAL)) { fprintf(stderr, "%s\n", dlerror()); return 5; }
    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "%s\n", dlerror()); return 5; }
    inst_ = (fmi2InstantiateTYPE *)dlsym(h, "fmi2Instantiate");
    setup_ = (fmi2SetupExperimentTYPE *)dlsym(h, "fmi2SetupExperiment");
    enter_ = (fmi2EnterInitializationModeTYPE *)dlsym(h, "fmi2EnterInitializationMode");
    exit_ = (fmi2ExitInitializationModeTYPE *)dlsym(h, "fmi2ExitInitializationMode");
    setr_ = (fmi2SetRealTYPE *)dlsym(h, "fmi2SetReal");
    getr_ = (fmi2GetRealTYPE *)dlsym(h, "fmi2GetReal");
    step_ = (fmi2DoStepTYPE *)dlsym(h, "fmi2DoStep");
    reset_ = (fmi2ResetTYPE *)dlsym(h, "fmi2Reset");
    free_ = (fmi2FreeInstanceTYPE *)dlsym(h, "fmi2FreeInstance");
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2ValueReference vr[3] = {(fmi2ValueReference)atoi(argv[4]),
                                (fmi2ValueReference)atoi(argv[5]),
                                (fmi2ValueReference)atoi(argv[6])};
    double swa = atof(argv[7]);
    int n = atoi(argv[8]);
    fmi2Component a = inst_("a", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2False);
    if (!a) { fprintf(stderr, "instantiate a failed\n"); return 6; }
    double one[1] = {swa}, two[2] = {swa, -0.5 * swa}, minus[1] = {-0.5 * swa};
    start(a);
    run("1", &a, one, 1, n, vr);
    reset_(a);
    start(a);
    run("2", &a, one, 1, n, vr);
    fmi2Component b = inst_("b", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2True);
    if (!b) { fprintf(stderr, "instantiate b failed\n"); return 7; }
    fmi2Component ab[2] = {a, b};
    reset_(a);
    start(a);
    start(b);
    run("3", ab, two, 2, n, vr);
    reset_(b);
    start(b);
    run("4", &b, minus, 1, n, vr);
    free_(a);
    free_(b);
    fflush(stdout);
    /* leave without the library's exit-time teardown: pythonfmu 0.7.0's embedded interpreter
       sometimes crashes while finalising at process exit (docs/fmu.md, limits) */
    _exit(0);
}
