/* Memory-check driver for the packaged EelSwimmer.so (tests/valgrind/run.sh).
 * dlopens the library and, CYCLES times over: instantiates, initialises with
 * a coarse body (solver.cells = 8, to keep valgrind's run short), makes 1000
 * steps of 10 ms while reading and writing values, gets, serialises,
 * deserialises, sets and frees FMU states, provokes refused calls, resets,
 * initialises and steps again, terminates and frees. Exits 1 on any
 * unexpected status; valgrind judges the memory. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../cross/fmi2.h"

static unsigned long messages;

/* The standard's variadic logger: format the message as printf would. */
static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    char text[4096];
    va_list args;
    (void)env;
    (void)name;
    (void)status;
    (void)category;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    messages += strlen(text) > 0;
}

#define FN(ret, name, ...) static ret (*name)(__VA_ARGS__)
FN(fmi2Component, fmi2Instantiate, const char *, int, const char *, const char *,
   const fmi2CallbackFunctions *, int, int);
FN(void, fmi2FreeInstance, fmi2Component);
FN(fmi2Status, fmi2SetupExperiment, fmi2Component, int, double, double, int, double);
FN(fmi2Status, fmi2EnterInitializationMode, fmi2Component);
FN(fmi2Status, fmi2ExitInitializationMode, fmi2Component);
FN(fmi2Status, fmi2Terminate, fmi2Component);
FN(fmi2Status, fmi2Reset, fmi2Component);
FN(fmi2Status, fmi2GetReal, fmi2Component, const fmi2ValueReference *, size_t, double *);
FN(fmi2Status, fmi2SetReal, fmi2Component, const fmi2ValueReference *, size_t, const double *);
FN(fmi2Status, fmi2GetInteger, fmi2Component, const fmi2ValueReference *, size_t, int *);
FN(fmi2Status, fmi2SetInteger, fmi2Component, const fmi2ValueReference *, size_t, const int *);
FN(fmi2Status, fmi2GetBoolean, fmi2Component, const fmi2ValueReference *, size_t, int *);
FN(fmi2Status, fmi2DoStep, fmi2Component, double, double, int);
FN(fmi2Status, fmi2GetFMUstate, fmi2Component, fmi2FMUstate *);
FN(fmi2Status, fmi2SetFMUstate, fmi2Component, fmi2FMUstate);
FN(fmi2Status, fmi2FreeFMUstate, fmi2Component, fmi2FMUstate *);
FN(fmi2Status, fmi2SerializedFMUstateSize, fmi2Component, fmi2FMUstate, size_t *);
FN(fmi2Status, fmi2SerializeFMUstate, fmi2Component, fmi2FMUstate, char *, size_t);
FN(fmi2Status, fmi2DeSerializeFMUstate, fmi2Component, const char *, size_t, fmi2FMUstate *);

static void *library;

static void *symbol(const char *name) {
    void *p = dlsym(library, name);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(1);
    }
    return p;
}

#define LOAD(name) *(void **)(&name) = symbol(#name)

static void expect(fmi2Status got, fmi2Status want, const char *what, int cycle) {
    if (got != want) {
        fprintf(stderr, "cycle %d: %s returned %d, expected %d\n", cycle, what, got, want);
        exit(1);
    }
}

/* fmi2OK, or fmi2Warning: N = 8 cells is coarser than the envelope of
 * docs/limits.md (8 cells per wavelength), which the FMU says once. */
static void expect_step(fmi2Status got, const char *what, int cycle) {
    if (got != 0 && got != 1) {
        expect(got, 0, what, cycle);
    }
}

static void initialise(fmi2Component c, int cycle) {
    const fmi2ValueReference cells = 25;
    const int coarse = 8;
    expect(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0, "fmi2SetupExperiment", cycle);
    expect(fmi2EnterInitializationMode(c), 0, "fmi2EnterInitializationMode", cycle);
    expect(fmi2SetInteger(c, &cells, 1, &coarse), 0, "fmi2SetInteger(solver.cells)", cycle);
    expect(fmi2ExitInitializationMode(c), 0, "fmi2ExitInitializationMode", cycle);
}

/* Get, serialise, deserialise and restore an FMU state; free both handles. */
static void round_trip_state(fmi2Component c, int cycle) {
    fmi2FMUstate state = NULL, copy = NULL;
    size_t size = 0;
    char *bytes;
    expect(fmi2GetFMUstate(c, &state), 0, "fmi2GetFMUstate", cycle);
    expect(fmi2GetFMUstate(c, &state), 0, "fmi2GetFMUstate (overwrite)", cycle);
    expect(fmi2SerializedFMUstateSize(c, state, &size), 0, "fmi2SerializedFMUstateSize", cycle);
    bytes = malloc(size);
    expect(fmi2SerializeFMUstate(c, state, bytes, size), 0, "fmi2SerializeFMUstate", cycle);
    expect(fmi2SerializeFMUstate(c, state, bytes, size / 2), 3, "fmi2SerializeFMUstate (short)", cycle);
    expect(fmi2DeSerializeFMUstate(c, bytes, size, &copy), 0, "fmi2DeSerializeFMUstate", cycle);
    bytes[size / 2] ^= 0x55; /* a damaged blob is refused, nothing leaks */
    {
        fmi2FMUstate bad = NULL;
        fmi2Status s = fmi2DeSerializeFMUstate(c, bytes, size, &bad);
        if (s == 0) {
            expect(fmi2FreeFMUstate(c, &bad), 0, "fmi2FreeFMUstate (damaged but valid)", cycle);
        }
    }
    free(bytes);
    expect(fmi2SetFMUstate(c, copy), 0, "fmi2SetFMUstate", cycle);
    expect(fmi2FreeFMUstate(c, &copy), 0, "fmi2FreeFMUstate", cycle);
    expect(fmi2FreeFMUstate(c, &state), 0, "fmi2FreeFMUstate", cycle);
    expect(fmi2SetFMUstate(c, (fmi2FMUstate)0x1234), 3, "fmi2SetFMUstate (foreign)", cycle);
}

int main(int argc, char **argv) {
    const fmi2ValueReference outputs[] = {200, 201, 202, 205, 212, 213, 217, 219, 225};
    const fmi2ValueReference turn = 105, amplitude = 100, count = 216, tail = 26;
    double values[9];
    int cycles, cycle, k, n = 0, flag = 0;
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    if (argc != 4) {
        fprintf(stderr, "usage: %s EelSwimmer.so GUID CYCLES\n", argv[0]);
        return 2;
    }
    library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment);
    LOAD(fmi2EnterInitializationMode); LOAD(fmi2ExitInitializationMode);
    LOAD(fmi2Terminate); LOAD(fmi2Reset); LOAD(fmi2GetReal); LOAD(fmi2SetReal);
    LOAD(fmi2GetInteger); LOAD(fmi2SetInteger); LOAD(fmi2GetBoolean); LOAD(fmi2DoStep);
    LOAD(fmi2GetFMUstate); LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate);
    LOAD(fmi2SerializedFMUstateSize); LOAD(fmi2SerializeFMUstate);
    LOAD(fmi2DeSerializeFMUstate);
    cycles = atoi(argv[3]);
    for (cycle = 0; cycle < cycles; cycle++) {
        double t = 0.0, h = 0.01, bad = 7.0, value;
        fmi2Component c = fmi2Instantiate("valgrind", 1, argv[2], "file:///nonexistent",
                                          &callbacks, 0, cycle % 2);
        if (!c) {
            fprintf(stderr, "cycle %d: fmi2Instantiate failed\n", cycle);
            return 1;
        }
        initialise(c, cycle);
        for (k = 0; k < 1000; k++) {
            expect_step(fmi2DoStep(c, t, h, 0), "fmi2DoStep", cycle);
            t += h;
            expect(fmi2GetReal(c, outputs, 9, values), 0, "fmi2GetReal", cycle);
            if (k % 250 == 100) {
                value = (k % 500 == 100) ? 0.3 : -0.3;
                expect(fmi2SetReal(c, &turn, 1, &value), 0, "fmi2SetReal(turn)", cycle);
                expect(fmi2SetReal(c, &amplitude, 1, &bad), 3, "fmi2SetReal(bad)", cycle);
            }
            if (k == 500) {
                round_trip_state(c, cycle);
            }
        }
        expect(fmi2GetInteger(c, &count, 1, &n), 0, "fmi2GetInteger", cycle);
        expect(fmi2GetBoolean(c, &tail, 1, &flag), 0, "fmi2GetBoolean", cycle);
        if (n < 5 || values[0] != values[0]) {
            fprintf(stderr, "cycle %d: %d gait cycles, head.x %g\n", cycle, n, values[0]);
            return 1;
        }
        expect(fmi2Reset(c), 0, "fmi2Reset", cycle);
        initialise(c, cycle);
        expect_step(fmi2DoStep(c, 0.0, h, 0), "fmi2DoStep after reset", cycle);
        expect(fmi2Terminate(c), 0, "fmi2Terminate", cycle);
        fmi2FreeInstance(c);
    }
    printf("%d cycles of 1000 steps, %lu log messages\n", cycles, messages);
    return 0;
}
