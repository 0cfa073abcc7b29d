#pragma once
// Internal to crossray_scene: the sizes of glTF accessor elements, and reading them. The
// readers index buffers without checks of their own: call them only on a model that
// validateModel (gltf_validate.hpp) accepted, which proved every range they touch.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "scene/gltf_tinygltf.hpp"

namespace crossray::gltf_detail {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read with memcpy");

// 0 for a component type glTF 2.0 does not allow.
inline std::size_t componentBytes(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

// Rows and columns of an element type (a vector is one column); {0, 0} when unknown.
struct ElementShape {
  std::size_t rows = 0, columns = 0;
  std::size_t components() const { return rows * columns; }
};

inline ElementShape elementShape(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return {1, 1};
    case TINYGLTF_TYPE_VEC2: return {2, 1};
    case TINYGLTF_TYPE_VEC3: return {3, 1};
    case TINYGLTF_TYPE_VEC4: return {4, 1};
    case TINYGLTF_TYPE_MAT2: return {2, 2};
    case TINYGLTF_TYPE_MAT3: return {3, 3};
    case TINYGLTF_TYPE_MAT4: return {4, 4};
    default: return {};
  }
}

// Matrix columns start on 4-byte boundaries (glTF 2.0, 3.6.2.4: MAT2 and MAT3 of bytes, MAT3
// of shorts are padded); other elements are tightly packed.
inline std::size_t columnStride(const tinygltf::Accessor& a) {
  const ElementShape s = elementShape(a.type);
  const std::size_t column = s.rows * componentBytes(a.componentType);
  return s.columns > 1 ? (column + 3) / 4 * 4 : column;
}

inline std::size_t elementBytes(const tinygltf::Accessor& a) {
  return elementShape(a.type).columns * columnStride(a);
}

inline std::size_t strideBytes(const tinygltf::Accessor& a, const tinygltf::BufferView& view) {
  return view.byteStride != 0 ? view.byteStride : elementBytes(a);
}

// One component as a double: normalized integers map to [0, 1] or [-1, 1] by the glTF 2.0
// table (section 3.11): c / (2^n - 1), signed ones c / (2^(n-1) - 1) clamped at -1.
inline double readComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? double(v) / 255.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
    default: {  // FLOAT
      float v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
  }
}

inline void readElement(const unsigned char* p, const tinygltf::Accessor& a, double* out) {
  const ElementShape s = elementShape(a.type);
  const std::size_t bytes = componentBytes(a.componentType), column = columnStride(a);
  for (std::size_t c = 0; c < s.columns; ++c) {
    for (std::size_t r = 0; r < s.rows; ++r) {
      out[c * s.rows + r] =
          readComponent(p + c * column + r * bytes, a.componentType, a.normalized);
    }
  }
}

inline const unsigned char* viewData(const tinygltf::Model& m, int view, std::size_t offset) {
  const tinygltf::BufferView& v = m.bufferViews[std::size_t(view)];
  return m.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + offset;
}

// The sparse substitution's target indices, in file order.
template <class F>
void forEachSparseIndex(const tinygltf::Model& m, const tinygltf::Accessor& a, F&& f) {
  const auto& s = a.sparse;
  const unsigned char* p = viewData(m, s.indices.bufferView, std::size_t(s.indices.byteOffset));
  const std::size_t bytes = componentBytes(s.indices.componentType);
  for (std::size_t k = 0; k < std::size_t(s.count); ++k) {
    f(k, std::uint32_t(readComponent(p + k * bytes, s.indices.componentType, false)));
  }
}

// Calls f(i, values) for every element i in order, then again for each element a sparse
// substitution replaces (glTF 2.0, 3.6.2.3): f writing values[0..components) into slot i
// ends with the accessor's data. An accessor without a buffer view is all zeros.
template <class F>
void forEachElement(const tinygltf::Model& m, int index, F&& f) {
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  double values[16] = {};
  if (a.bufferView >= 0) {
    const unsigned char* base = viewData(m, a.bufferView, a.byteOffset);
    const std::size_t stride = strideBytes(a, m.bufferViews[std::size_t(a.bufferView)]);
    for (std::size_t i = 0; i < a.count; ++i) {
      readElement(base + i * stride, a, values);
      f(i, static_cast<const double*>(values));
    }
  } else {
    for (std::size_t i = 0; i < a.count; ++i) f(i, static_cast<const double*>(values));
  }
  if (a.sparse.isSparse) {
    const unsigned char* data =
        viewData(m, a.sparse.values.bufferView, std::size_t(a.sparse.values.byteOffset));
    const std::size_t element = elementBytes(a);
    forEachSparseIndex(m, a, [&](std::size_t k, std::uint32_t target) {
      readElement(data + k * element, a, values);
      f(std::size_t(target), static_cast<const double*>(values));
    });
  }
}

}  // namespace crossray::gltf_detail
