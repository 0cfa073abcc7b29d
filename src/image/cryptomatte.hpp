#pragma once
// The object ids of a render made usable without the scene file: crossray's id manifest (which
// name each value of the `id` layer stands for) and Cryptomatte (Psyop's Cryptomatte
// Specification 1.1.0), the ID mattes compositors key from: per pixel the objects its samples
// hit, ranked by coverage, each as a float made from the MurmurHash3 of its name, in the layers
// CryptoObject00 .. CryptoObject02 (ranks 0 to 5):
//   CryptoObject0k.R  the id of rank 2k      CryptoObject0k.G  its coverage
//   CryptoObject0k.B  the id of rank 2k + 1  CryptoObject0k.A  its coverage
// and the header attributes cryptomatte/<key>/name, hash, conversion and manifest.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "frame/frame.hpp"
#include "image/image.hpp"

namespace crossray {

// MurmurHash3_x86_32 (Austin Appleby's MurmurHash3, the 32-bit variant) of `key`'s bytes.
std::uint32_t murmurHash3_32(std::string_view key, std::uint32_t seed = 0);

// The specification's uint32_to_float32: the hash's bits as a float with the exponent clamped
// to [1, 254], so that no id is zero (the empty rank's), a denormal, an infinity or a NaN.
float cryptomatteFloat(std::uint32_t hash);

// A pixel id as the manifest writes it: the float's bits as 8 lower-case hex digits ("%08x").
std::string cryptomatteHex(float id);

// The layer crossray writes, and its metadata key: the first 7 hex digits of the name's hash
// (the specification's suggestion; the same key in every image).
inline constexpr std::string_view kCryptomatteLayer = "CryptoObject";
std::string cryptomatteKey(std::string_view layer);

// Whether `channel` is one of the CryptoObject layers' (stored as 32-bit float whatever the
// precision: a half would change the ids).
bool isCryptomatteChannel(std::string_view channel);

// `names[i]` names object id i + 1 (0 is the background) throughout.

// crossray's id manifest, a JSON object from each id (as a decimal string, in increasing
// order) to its object's name: {"1":"floor","2":"clay ball"}.
std::string idManifest(const std::vector<std::string>& names);

// The CryptoObject layer's header: cryptomatte/<key>/name = CryptoObject, /hash =
// MurmurHash3_32, /conversion = uint32_to_float32, /manifest = a JSON object from each name
// to its id's hex (cryptomatteHex), in id order; objects of one name share one id. A name
// that is not UTF-8 is written with U+FFFD for its bad bytes (the hash is of its bytes).
std::vector<Attribute> cryptomatteAttributes(const std::vector<std::string>& names);

// Adds the CryptoObject00 .. 02 channels to `image`, the frame's window: the frame's ranked
// coverage (Frame::coverage), or for a frame without it each pixel's objectId with coverage 1
// (0 where nothing was hit). Throws InputError for an id without a name.
void addCryptomatteChannels(Image& image, const Frame& frame,
                            const std::vector<std::string>& names);

}  // namespace crossray
