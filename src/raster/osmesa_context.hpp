#pragma once
// Internal to the raster library: the few OSMesa calls, kept away from GL/glcorearb.h.
namespace crossray::osmesa {

struct Context;
Context* create(int threads);  // made current; throws RenderError
void destroy(Context* context);
void* procAddress(const char* name);

}  // namespace crossray::osmesa
