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
