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

#include "experiment.h"
#include "library.h"

#include "fmi2.h"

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

/* One output: its type letter, value reference and name. */
typedef struct {
    char type;
    fmi2ValueReference vr;
    const char *name;
} Output;

static int parse_output(const char *spec, Output *out) {
    unsigned long vr;
    if (!parse_type_and_vr(spec, "RIB", &out->type, &vr, &out->name)) {
        return 0;
    }
    out->vr = (fmi2ValueReference)vr;
    return 1;
}

static Output outputs[MAX_OUTPUTS];
static int n_outputs;

/* Every output's value as 64 bits: a Real's IEEE 754 bits, an Integer's or
 * Boolean's value. */
static size_t read_outputs(void *c, uint64_t *bits, int step) {
    int i;
    for (i = 0; i < n_outputs; i++) {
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
    return (size_t)n_outputs;
}

static void print_outputs(const uint64_t *bits, int step) {
    int i;
    for (i = 0; i < n_outputs; i++) {
        print_value(step, outputs[i].name, outputs[i].type, bits[i]);
    }
}

static void do_step(void *c, int step) { expect_step(fmi2DoStep(c, step * STEP_SIZE, STEP_SIZE, 1), "fmi2DoStep", step); }

static void *get_state(void *c, int step) {
    fmi2FMUstate state = NULL;
    size_t size = 0;
    char *bytes;
    expect(fmi2GetFMUstate(c, &state), "fmi2GetFMUstate", step);
    expect(fmi2SerializedFMUstateSize(c, state, &size), "fmi2SerializedFMUstateSize", step);
    bytes = malloc(size ? size : 1);
    expect(fmi2SerializeFMUstate(c, state, bytes, size), "fmi2SerializeFMUstate", step);
    print_state_checksum((const unsigned char *)bytes, size, step);
    free(bytes);
    return state;
}

static void set_state(void *c, void *state, int step) { expect(fmi2SetFMUstate(c, state), "fmi2SetFMUstate", step); }

static void free_state(void *c, void *state, int step) {
    expect(fmi2FreeFMUstate(c, &state), "fmi2FreeFMUstate", step);
}

static const Driver fmi2 = {read_outputs, print_outputs, do_step, get_state, set_state, free_state};

int main(int argc, char **argv) {
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c;
    int i;
    n_outputs = argc - 3;
    if (argc < 4 || n_outputs > MAX_OUTPUTS) {
        fprintf(stderr, "usage: %s LIBRARY GUID R:VR:NAME|I:VR:NAME|B:VR:NAME ...\n", argv[0]);
        return 2;
    }
    for (i = 0; i < n_outputs; i++) {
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
    run_experiment(&fmi2, c);
    expect(fmi2Terminate(c), "fmi2Terminate", STEPS);
    fmi2FreeInstance(c);
    printf("done %d steps, %lu log messages\n", STEPS, messages);
    return 0;
}
