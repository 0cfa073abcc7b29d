// The sanitizer runtimes' default settings, compiled into every executable of a sanitized
// build (CROSSRAY_SANITIZE, CROSSRAY_FUZZ: cmake/CrossrayWarnings.cmake). The runtimes ask the
// executable alone for these hooks (a copy in a library the executable opens at run time never
// reaches them), and read ASAN_OPTIONS / LSAN_OPTIONS after them, so a user's settings still win.

// CROSSRAY_EXTRA_ASAN_OPTIONS: a target's own additions, each starting with ':'.
#ifndef CROSSRAY_EXTRA_ASAN_OPTIONS
#define CROSSRAY_EXTRA_ASAN_OPTIONS ""
#endif

// intercept_tls_get_addr=0: the __tls_get_addr interceptor of Debian 12's runtimes (GCC 12,
// LLVM 14) takes a dynamic TLS block that happens to start 16 bytes into a page for glibc 2.19's
// header and records the two words before it as the block's range. At exit LeakSanitizer scans
// that range and its tracer faults ("Tracer caught signal 11 ... LeakSanitizer has encountered
// a fatal error") after the program itself succeeded: measured on `crossray check` (which opens
// Mesa at run time, the likely owner of the block), 8 runs of 30 died, 0 of 40 with this setting.
// Leak checking stays on; blocks of dynamic TLS are no longer scanned for pointers.
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() {
  return "intercept_tls_get_addr=0" CROSSRAY_EXTRA_ASAN_OPTIONS;
}

// Mesa 22.3's OSMesa allocates a framebuffer in OSMesaMakeCurrent that OSMesaDestroyContext
// never frees (about 500 bytes per context; releasing the context first does not help).
// LeakSanitizer would fail every sanitized run of the raster path on memory that is not ours:
// leaks whose stack is inside libOSMesa are suppressed, and only those.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
// ... without the "Suppressions used" report on stderr, which the command's users would see.
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
