/* The FMI 3.0 counterpart of driver.c (tests/cross/run.sh): built natively, with
 * mingw-w64 (run under wine) and with the aarch64 cross gcc (run under
 * qemu-aarch64), it loads one library of the FMI 3 archive, runs the same
 * default experiment through FMI 3.0 Co-Simulation (0 to 20 s in 2000 steps of
 * 0.01 s), and prints every output in driver.c's format, an array's elements
 * under the names FMI 2 gives them (torque.bending[1], ...), so that compare.py
 * can hold each platform against linux64 and against the FMI 2 run. The same
 * rollback at t = 10 s: an FMU state taken, 100 steps, restored, redone, every
 * output bit-identical, and the serialised state's size and checksum printed.
 *
 *   driver3 LIBRARY TOKEN F:VR:NAME:COUNT|I:VR:NAME:1|B:VR:NAME:1 ...
 *
 * Exits 1 on any unexpected status or rollback mismatch, 2 on bad usage. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiment.h"
#include "library.h"

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef int fmi3Status; /* fmi3OK = 0, fmi3Warning = 1, fmi3Discard = 2, fmi3Error = 3 */
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

static unsigned long messages;
static void log_message(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env;
    messages++;
    if (status >= 3) {
        fprintf(stderr, "[%s] %s\n", category, message);
    }
}

FN(fmi3Instance, fmi3InstantiateCoSimulation, const char *, const char *, const char *, bool, bool,
   bool, bool, const fmi3ValueReference *, size_t, void *, fmi3LogMessageCallback, void *);
FN(void, fmi3FreeInstance, fmi3Instance);
FN(fmi3Status, fmi3EnterInitializationMode, fmi3Instance, bool, double, double, bool, double);
FN(fmi3Status, fmi3ExitInitializationMode, fmi3Instance);
FN(fmi3Status, fmi3Terminate, fmi3Instance);
FN(fmi3Status, fmi3GetFloat64, fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
FN(fmi3Status, fmi3GetInt32, fmi3Instance, const fmi3ValueReference *, size_t, int32_t *, size_t);
FN(fmi3Status, fmi3GetBoolean, fmi3Instance, const fmi3ValueReference *, size_t, bool *, size_t);
FN(fmi3Status, fmi3DoStep, fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
FN(fmi3Status, fmi3GetFMUState, fmi3Instance, fmi3FMUState *);
FN(fmi3Status, fmi3SetFMUState, fmi3Instance, fmi3FMUState);
FN(fmi3Status, fmi3FreeFMUState, fmi3Instance, fmi3FMUState *);
FN(fmi3Status, fmi3SerializedFMUStateSize, fmi3Instance, fmi3FMUState, size_t *);
FN(fmi3Status, fmi3SerializeFMUState, fmi3Instance, fmi3FMUState, uint8_t *, size_t);

static void load_api(void) {
    LOAD(fmi3InstantiateCoSimulation); LOAD(fmi3FreeInstance); LOAD(fmi3EnterInitializationMode);
    LOAD(fmi3ExitInitializationMode); LOAD(fmi3Terminate); LOAD(fmi3GetFloat64);
    LOAD(fmi3GetInt32); LOAD(fmi3GetBoolean); LOAD(fmi3DoStep); LOAD(fmi3GetFMUState);
    LOAD(fmi3SetFMUState); LOAD(fmi3FreeFMUState); LOAD(fmi3SerializedFMUStateSize);
    LOAD(fmi3SerializeFMUState);
}

/* One output: its type letter, value reference, name and number of values. */
typedef struct {
    char type;
    fmi3ValueReference vr;
    char name[128];
    size_t count;
} Output;

static int parse_output(const char *spec, Output *out) {
    char *end;
    const char *name, *count;
    unsigned long vr;
    size_t length;
    if (!parse_type_and_vr(spec, "FIB", &out->type, &vr, &name)) {
        return 0;
    }
    count = strrchr(name, ':');
    if (!count || count == name) {
        return 0;
    }
    length = (size_t)(count - name);
    if (length >= sizeof out->name) {
        return 0;
    }
    out->vr = (fmi3ValueReference)vr;
    memcpy(out->name, name, length);
    out->name[length] = '\0';
    out->count = strtoul(count + 1, &end, 10);
    return *end == '\0' && out->count >= 1 && (out->type == 'F' || out->count == 1);
}

static Output outputs[MAX_OUTPUTS];
static int n_outputs;

/* Every value as 64 bits: a Float64's IEEE 754 bits, an Int32's or Boolean's value. */
static size_t read_outputs(void *c, uint64_t *bits, int step) {
    size_t k = 0, j;
    int i;
    for (i = 0; i < n_outputs; i++) {
        if (outputs[i].type == 'F') {
            double x[MAX_VALUES];
            expect(fmi3GetFloat64(c, &outputs[i].vr, 1, x, outputs[i].count), "fmi3GetFloat64", step);
            for (j = 0; j < outputs[i].count; j++) {
                memcpy(&bits[k++], &x[j], sizeof x[j]);
            }
        } else if (outputs[i].type == 'I') {
            int32_t v;
            expect(fmi3GetInt32(c, &outputs[i].vr, 1, &v, 1), "fmi3GetInt32", step);
            bits[k++] = (uint64_t)(int64_t)v;
        } else {
            bool v;
            expect(fmi3GetBoolean(c, &outputs[i].vr, 1, &v, 1), "fmi3GetBoolean", step);
            bits[k++] = v ? 1 : 0;
        }
    }
    return k;
}

/* driver.c's lines: Float64 as R, an array element as NAME[i] (1-based). */
static void print_outputs(const uint64_t *bits, int step) {
    size_t k = 0, j;
    int i;
    for (i = 0; i < n_outputs; i++) {
        char kind = outputs[i].type == 'F' ? 'R' : outputs[i].type;
        for (j = 0; j < outputs[i].count; j++, k++) {
            if (outputs[i].count == 1) {
                print_value(step, outputs[i].name, kind, bits[k]);
            } else {
                char element[sizeof outputs[i].name + 24];
                sprintf(element, "%s[%lu]", outputs[i].name, (unsigned long)(j + 1));
                print_value(step, element, kind, bits[k]);
            }
        }
    }
}

static void do_step(void *c, int step) {
    bool event, terminate, early;
    double last;
    expect_step(fmi3DoStep(c, step * STEP_SIZE, STEP_SIZE, true, &event, &terminate, &early, &last),
                "fmi3DoStep", step);
}

static void *get_state(void *c, int step) {
    fmi3FMUState state = NULL;
    size_t size = 0;
    uint8_t *bytes;
    expect(fmi3GetFMUState(c, &state), "fmi3GetFMUState", step);
    expect(fmi3SerializedFMUStateSize(c, state, &size), "fmi3SerializedFMUStateSize", step);
    bytes = malloc(size ? size : 1);
    expect(fmi3SerializeFMUState(c, state, bytes, size), "fmi3SerializeFMUState", step);
    print_state_checksum(bytes, size, step);
    free(bytes);
    return state;
}

static void set_state(void *c, void *state, int step) { expect(fmi3SetFMUState(c, state), "fmi3SetFMUState", step); }

static void free_state(void *c, void *state, int step) {
    expect(fmi3FreeFMUState(c, &state), "fmi3FreeFMUState", step);
}

static const Driver fmi3 = {read_outputs, print_outputs, do_step, get_state, set_state, free_state};

int main(int argc, char **argv) {
    fmi3Instance c;
    size_t values = 0;
    int i;
    n_outputs = argc - 3;
    if (argc < 4 || n_outputs > MAX_OUTPUTS) {
        fprintf(stderr, "usage: %s LIBRARY TOKEN F:VR:NAME:COUNT|I:VR:NAME:1|B:VR:NAME:1 ...\n", argv[0]);
        return 2;
    }
    for (i = 0; i < n_outputs; i++) {
        if (!parse_output(argv[i + 3], &outputs[i])) {
            fprintf(stderr, "bad output %s (want F:VR:NAME:COUNT, I:VR:NAME:1 or B:VR:NAME:1)\n", argv[i + 3]);
            return 2;
        }
        values += outputs[i].count;
    }
    if (values > MAX_VALUES) {
        fprintf(stderr, "%lu values, at most %d\n", (unsigned long)values, MAX_VALUES);
        return 2;
    }
    if (!open_library(argv[1])) {
        return 1;
    }
    load_api();
    c = fmi3InstantiateCoSimulation("cross", argv[2], NULL, false, false, false, false, NULL, 0, NULL,
                                    log_message, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        return 1;
    }
    expect(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, STEPS * STEP_SIZE),
           "fmi3EnterInitializationMode", 0);
    expect(fmi3ExitInitializationMode(c), "fmi3ExitInitializationMode", 0);
    run_experiment(&fmi3, c);
    expect(fmi3Terminate(c), "fmi3Terminate", STEPS);
    fmi3FreeInstance(c);
    printf("done %d steps, %lu log messages\n", STEPS, messages);
    return 0;
}
