/* The experiment both cross drivers run (driver.c for FMI 2.0, driver3.c for
 * FMI 3.0), written once: 0 to 20 s in 2000 steps of 0.01 s, every output
 * printed as 64 bits at every 500th step, and at t = 10 s a rollback (an FMU
 * state taken, 100 steps, restored, redone: every value bit-identical) with the
 * serialised state's size and FNV-1a checksum printed. Each driver supplies its
 * FMI version's calls through a Driver; both versions' instances and states are
 * opaque pointers and their statuses ints (OK = 0, Warning = 1). */
#ifndef EELSWIMMER_CROSS_EXPERIMENT_H
#define EELSWIMMER_CROSS_EXPERIMENT_H

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define STEPS 2000
#define STEP_SIZE 0.01
#define REPORT_EVERY 500
#define ROLLBACK_AT 1000
#define ROLLBACK_STEPS 100
#define MAX_OUTPUTS 256
#define MAX_VALUES 512

/* Declares the function pointer `name`, resolved later with LOAD(name). */
#define FN(ret, name, ...) static ret (*name)(__VA_ARGS__)

static void expect(int got, const char *what, int step) {
    if (got != 0) {
        fprintf(stderr, "step %d: %s returned %d\n", step, what, got);
        exit(1);
    }
}

/* A step's status: a Warning is a note from the model, not a failure. */
static void expect_step(int got, const char *what, int step) {
    if (got != 0 && got != 1) {
        expect(got, what, step);
    }
}

/* Parses "T:VR:REST" with T one of `types`; 0 unless well formed. */
static int parse_type_and_vr(const char *spec, const char *types, char *type, unsigned long *vr,
                             const char **rest) {
    char *end;
    if (spec[0] == '\0' || !strchr(types, spec[0]) || spec[1] != ':') {
        return 0;
    }
    *vr = strtoul(spec + 2, &end, 10);
    if (end == spec + 2 || *end != ':' || end[1] == '\0') {
        return 0;
    }
    *type = spec[0];
    *rest = end + 1;
    return 1;
}

static void print_value(int step, const char *name, char kind, uint64_t bits) {
    printf("value %d %s %c %016" PRIx64 "\n", step, name, kind, bits);
}

/* FNV-1a of the serialised state, so the platforms' blobs can be compared. */
static void print_state_checksum(const unsigned char *bytes, size_t size, int step) {
    uint64_t hash = 1469598103934665603ULL;
    size_t i;
    for (i = 0; i < size; i++) {
        hash = (hash ^ bytes[i]) * 1099511628211ULL;
    }
    printf("state %d size %lu fnv1a %016" PRIx64 "\n", step, (unsigned long)size, hash);
}

/* One FMI version's calls on an instance, over the outputs the driver parsed. */
typedef struct {
    /* Every output's values as 64 bits; returns how many. */
    size_t (*read_outputs)(void *instance, uint64_t *bits, int step);
    void (*print_outputs)(const uint64_t *bits, int step);
    void (*do_step)(void *instance, int step);
    /* Takes an FMU state and prints its serialised size and checksum. */
    void *(*get_state)(void *instance, int step);
    void (*set_state)(void *instance, void *state, int step);
    void (*free_state)(void *instance, void *state, int step);
} Driver;

/* Get a state, step ahead, set it back, redo: the redone outputs must be the
 * same bits at every step. Leaves the instance ROLLBACK_STEPS steps on. */
static void rollback(const Driver *d, void *instance, int from) {
    static uint64_t first[ROLLBACK_STEPS][MAX_VALUES];
    uint64_t again[MAX_VALUES];
    size_t i, count = 0;
    int k;
    void *state = d->get_state(instance, from);
    for (k = 0; k < ROLLBACK_STEPS; k++) {
        d->do_step(instance, from + k);
        count = d->read_outputs(instance, first[k], from + k + 1);
    }
    d->set_state(instance, state, from);
    for (k = 0; k < ROLLBACK_STEPS; k++) {
        d->do_step(instance, from + k);
        d->read_outputs(instance, again, from + k + 1);
        for (i = 0; i < count; i++) {
            if (again[i] != first[k][i]) {
                fprintf(stderr, "rollback: value %lu differs after step %d (%016" PRIx64 " then %016" PRIx64 ")\n",
                        (unsigned long)i, from + k + 1, first[k][i], again[i]);
                exit(1);
            }
        }
    }
    d->free_state(instance, state, from);
    printf("rollback %d steps from step %d: bit-identical\n", ROLLBACK_STEPS, from);
}

/* The steps from 0 to STEPS on an initialised instance, the rollback among them. */
static void run_experiment(const Driver *d, void *instance) {
    static uint64_t bits[MAX_VALUES];
    int step;
    for (step = 0; step <= STEPS; step++) {
        if (step % REPORT_EVERY == 0) {
            d->read_outputs(instance, bits, step);
            d->print_outputs(bits, step);
        }
        if (step == ROLLBACK_AT) { /* leaves the instance at ROLLBACK_AT + ROLLBACK_STEPS */
            rollback(d, instance, step);
            step += ROLLBACK_STEPS;
        }
        if (step < STEPS) {
            d->do_step(instance, step);
        }
    }
}

#endif
