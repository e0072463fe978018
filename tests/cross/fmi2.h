/* The FMI 2.0 C types the project's C importers use (tests/cross/driver.c,
 * tests/valgrind/driver.c), declared once. */
#ifndef EELSWIMMER_TESTS_FMI2_H
#define EELSWIMMER_TESTS_FMI2_H

#include <stddef.h>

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

#endif
