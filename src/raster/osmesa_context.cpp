// The OSMesa half of GlContext. GL/osmesa.h includes GL/gl.h, whose guards would hide parts
// of GL/glcorearb.h, so the two headers live in different translation units.
#include <GL/osmesa.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "math/errors.hpp"
#include "raster/osmesa_context.hpp"

namespace crossray::osmesa {

struct Context {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy = std::vector<unsigned char>(4, 0);
};

Context* create(int threads) {
  if (threads > 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  auto* c = new Context;
  c->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!c->context) {
    delete c;
    throw RenderError("OSMesa could not create an OpenGL 4.5 core-profile context");
  }
  if (!OSMesaMakeCurrent(c->context, c->dummy.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(c->context);
    delete c;
    throw RenderError("OSMesaMakeCurrent failed on the 1x1 dummy buffer");
  }
  return c;
}

void destroy(Context* c) {
  if (!c) return;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // release the dummy buffer first
  OSMesaDestroyContext(c->context);
  delete c;
}

void* procAddress(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

}  // namespace crossray::osmesa

// Mesa 22.3's OSMesa allocates a framebuffer in OSMesaMakeCurrent that OSMesaDestroyContext
// never frees (about 500 bytes per context; releasing the context first does not help).
// LeakSanitizer would fail every sanitizer run of the raster path, the crossray executable
// included, on memory that is not ours: suppress leaks whose stack is inside libOSMesa only.
// The hook is LSan's documented default-suppressions callback (the crossray command, which
// opens this layer as a module, declares its own: cli/modules.cpp); without a sanitizer it is an
// unused function.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
// ... and without the "Suppressions used" report on stderr, which the CLI's users would see.
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
