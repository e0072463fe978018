/* Cross-platform driver for the FMU's binaries (tests/cross/run.sh).
 *
 * Built natively (gcc), with mingw-w64 (run under wine) and with the aarch64
 * cross gcc (run under qemu-aarch64), it loads one EelSwimmer library, runs the
 * default experiment 0 to 20 s in 2000 steps of 0.01 s, and at every 500th step
 * prints every output given on the command line as the 64 bits of its value, so
 * that run.sh can compare the platforms bit for bit. At t = 10 s it takes an FMU
 * state, makes 100 steps, restores the state, redoes the 100 steps and fails
 * unless the redone outputs are bit-identical to the first ones; it also prints
 * the size and a checksum of the serialised state.
 *
 *   driver LIBRARY GUID R:VR:NAME|I:VR:NAME|B:VR:NAME ...
 *
 * Exits 1 on any unexpected status or rollback mismatch, 2 on bad usage. */
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library.h"

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status; /* fmi2OK = 0, fmi2Warning = 1, fmi2Discard = 2, fmi2Error = 3 */
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

#define STEPS 2000
#define STEP_SIZE 0.01
#define REPORT_EVERY 500
#define ROLLBACK_AT 1000
#define ROLLBACK_STEPS 100
#define MAX_OUTPUTS 256

/* The standard's variadic logger: errors are shown, the rest is counted. */
static unsigned long messages;
static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    va_list args;
    (void)env;
    (void)name;
    messages++;
    if (status >= 3) {
        fprintf(stderr, "[%s] ", category);
        va_start(args, message);
        vfprintf(stderr, message, args);
        va_end(args);
        fputc('\n', stderr);
    }
}

#define FN(ret, name, ...) static ret (*name)(__VA_ARGS__)
FN(fmi2Component, fmi2Instantiate, const char *, int, const char *, const char *,
   const fmi2CallbackFunctions *, int, int);
FN(void, fmi2FreeInstance, fmi2Component);
FN(fmi2Status, fmi2SetupExperiment, fmi2Component, int, double, double, int, double);
FN(fmi2Status, fmi2EnterInitializationMode, fmi2Component);
FN(fmi2Status, fmi2ExitInitializationMode, fmi2Component);
FN(fmi2Status, fmi2Terminate, fmi2Component);
FN(fmi2Status, fmi2GetReal, fmi2Component, const fmi2ValueReference *, size_t, double *);
FN(fmi2Status, fmi2GetInteger, fmi2Component, const fmi2ValueReference *, size_t, int *);
FN(fmi2Status, fmi2GetBoolean, fmi2Component, const fmi2ValueReference *, size_t, int *);
FN(fmi2Status, fmi2DoStep, fmi2Component, double, double, int);
FN(fmi2Status, fmi2GetFMUstate, fmi2Component, fmi2FMUstate *);
FN(fmi2Status, fmi2SetFMUstate, fmi2Component, fmi2FMUstate);
FN(fmi2Status, fmi2FreeFMUstate, fmi2Component, fmi2FMUstate *);
FN(fmi2Status, fmi2SerializedFMUstateSize, fmi2Component, fmi2FMUstate, size_t *);
FN(fmi2Status, fmi2SerializeFMUstate, fmi2Component, fmi2FMUstate, char *, size_t);

static void load_api(void) {
    LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment);
    LOAD(fmi2EnterInitializationMode); LOAD(fmi2ExitInitializationMode);
    LOAD(fmi2Terminate); LOAD(fmi2GetReal); LOAD(fmi2GetInteger); LOAD(fmi2GetBoolean);
    LOAD(fmi2DoStep); LOAD(fmi2GetFMUstate); LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate);
    LOAD(fmi2SerializedFMUstateSize); LOAD(fmi2SerializeFMUstate);
}

static void expect(fmi2Status got, const char *what, int step) {
    if (got != 0) {
        fprintf(stderr, "step %d: %s returned %d\n", step, what, got);
        exit(1);
    }
}

/* One output: its type letter, value reference and name. */
typedef struct {
    char type;
    fmi2ValueReference vr;
    const char *name;
} Output;

static int parse_output(const char *spec, Output *out) {
    char *end;
    unsigned long vr;
    if ((spec[0] != 'R' && spec[0] != 'I' && spec[0] != 'B') || spec[1] != ':') {
        return 0;
    }
    vr = strtoul(spec + 2, &end, 10);
    if (end == spec + 2 || *end != ':' || end[1] == '\0') {
        return 0;
    }
    out->type = spec[0];
    out->vr = (fmi2ValueReference)vr;
    out->name = end + 1;
    return 1;
}

/* Every output's value as 64 bits: a Real's IEEE 754 bits, an Integer's or
 * Boolean's value. */
static void read_outputs(fmi2Component c, const Output *outputs, int n, uint64_t *bits, int step) {
    int i;
    for (i = 0; i < n; i++) {
        if (outputs[i].type == 'R') {
            double x;
            expect(fmi2GetReal(c, &outputs[i].vr, 1, &x), "fmi2GetReal", step);
            memcpy(&bits[i], &x, sizeof x);
        } else {
            int v;
            if (outputs[i].type == 'I') {
                expect(fmi2GetInteger(c, &outputs[i].vr, 1, &v), "fmi2GetInteger", step);
            } else {
                expect(fmi2GetBoolean(c, &outputs[i].vr, 1, &v), "fmi2GetBoolean", step);
            }
            bits[i] = (uint64_t)(int64_t)v;
        }
    }
}

static void print_outputs(const Output *outputs, int n, const uint64_t *bits, int step) {
    int i;
    for (i = 0; i < n; i++) {
        printf("value %d %s %c %016" PRIx64 "\n", step, outputs[i].name, outputs[i].type, bits[i]);
    }
}

static void do_step(fmi2Component c, int step) {
    fmi2Status s = fmi2DoStep(c, step * STEP_SIZE, STEP_SIZE, 1);
    if (s != 0 && s != 1) { /* fmi2Warning: a note from the model, not a failure */
        expect(s, "fmi2DoStep", step);
    }
}

/* FNV-1a of the serialised state, so the platforms' blobs can be compared. */
static void print_serialised_state(fmi2Component c, fmi2FMUstate state, int step) {
    size_t size = 0, i;
    uint64_t hash = 1469598103934665603ULL;
    char *bytes;
    expect(fmi2SerializedFMUstateSize(c, state, &size), "fmi2SerializedFMUstateSize", step);
    bytes = malloc(size ? size : 1);
    expect(fmi2SerializeFMUstate(c, state, bytes, size), "fmi2SerializeFMUstate", step);
    for (i = 0; i < size; i++) {
        hash = (hash ^ (unsigned char)bytes[i]) * 1099511628211ULL;
    }
    free(bytes);
    printf("state %d size %lu fnv1a %016" PRIx64 "\n", step, (unsigned long)size, hash);
}

/* Get a state, step ahead, set it back, redo: the redone outputs must be the
 * same bits at every step. Leaves the instance ROLLBACK_STEPS steps on. */
static void rollback(fmi2Component c, const Output *outputs, int n, int from) {
    static uint64_t first[ROLLBACK_STEPS][MAX_OUTPUTS];
    uint64_t again[MAX_OUTPUTS];
    fmi2FMUstate state = NULL;
    int k, i;
    expect(fmi2GetFMUstate(c, &state), "fmi2GetFMUstate", from);
    print_serialised_state(c, state, from);
    for (k = 0; k < ROLLBACK_STEPS; k++) {
        do_step(c, from + k);
        read_outputs(c, outputs, n, first[k], from + k + 1);
    }
    expect(fmi2SetFMUstate(c, state), "fmi2SetFMUstate", from);
    for (k = 0; k < ROLLBACK_STEPS; k++) {
        do_step(c, from + k);
        read_outputs(c, outputs, n, again, from + k + 1);
        for (i = 0; i < n; i++) {
            if (again[i] != first[k][i]) {
                fprintf(stderr, "rollback: %s differs after step %d (%016" PRIx64 " then %016" PRIx64 ")\n",
                        outputs[i].name, from + k + 1, first[k][i], again[i]);
                exit(1);
            }
        }
    }
    expect(fmi2FreeFMUstate(c, &state), "fmi2FreeFMUstate", from);
    printf("rollback %d steps from step %d: bit-identical\n", ROLLBACK_STEPS, from);
}

int main(int argc, char **argv) {
    static Output outputs[MAX_OUTPUTS];
    static uint64_t bits[MAX_OUTPUTS];
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c;
    int n = argc - 3, i, step;
    if (argc < 4 || n > MAX_OUTPUTS) {
        fprintf(stderr, "usage: %s LIBRARY GUID R:VR:NAME|I:VR:NAME|B:VR:NAME ...\n", argv[0]);
        return 2;
    }
    for (i = 0; i < n; i++) {
        if (!parse_output(argv[i + 3], &outputs[i])) {
            fprintf(stderr, "bad output %s (want R:VR:NAME, I:VR:NAME or B:VR:NAME)\n", argv[i + 3]);
            return 2;
        }
    }
    if (!open_library(argv[1])) {
        return 1;
    }
    load_api();
    c = fmi2Instantiate("cross", 1, argv[2], "file:///nonexistent", &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 1;
    }
    expect(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, STEPS * STEP_SIZE), "fmi2SetupExperiment", 0);
    expect(fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode", 0);
    expect(fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode", 0);
    for (step = 0; step <= STEPS; step++) {
        if (step % REPORT_EVERY == 0) {
            read_outputs(c, outputs, n, bits, step);
            print_outputs(outputs, n, bits, step);
        }
        if (step == ROLLBACK_AT) { /* leaves the instance at ROLLBACK_AT + ROLLBACK_STEPS */
            rollback(c, outputs, n, step);
            step += ROLLBACK_STEPS;
        }
        if (step < STEPS) {
            do_step(c, step);
        }
    }
    expect(fmi2Terminate(c), "fmi2Terminate", STEPS);
    fmi2FreeInstance(c);
    printf("done %d steps, %lu log messages\n", STEPS, messages);
    return 0;
}
