/* The library loading both cross drivers share (driver.c for FMI 2.0,
 * driver3.c for FMI 3.0): LoadLibrary/GetProcAddress on Windows, dlopen/dlsym
 * elsewhere, and a lookup that exits when a symbol is missing. */
#ifndef EELSWIMMER_CROSS_LIBRARY_H
#define EELSWIMMER_CROSS_LIBRARY_H

#include <stdio.h>
#include <stdlib.h>

#ifdef _WIN32
#include <windows.h>
static HMODULE library;
static int open_library(const char *path) {
    library = LoadLibraryA(path);
    if (!library) {
        fprintf(stderr, "LoadLibrary(%s) failed: error %lu\n", path, GetLastError());
    }
    return library != NULL;
}
static void *find_symbol(const char *name) { return (void *)GetProcAddress(library, name); }
#else
#include <dlfcn.h>
static void *library;
static int open_library(const char *path) {
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
    }
    return library != NULL;
}
static void *find_symbol(const char *name) { return dlsym(library, name); }
#endif

static void *symbol(const char *name) {
    void *p = find_symbol(name);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(1);
    }
    return p;
}

/* Resolves the function pointer `name` (declared with the C function's name). */
#define LOAD(name) *(void **)(&name) = symbol(#name)

#endif
