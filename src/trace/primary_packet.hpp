#pragma once
// Camera rays traced as packets: a block of the tile renderer's pixels at one sample index
// (trace/tile_renderer.hpp) goes to the accelerator as one packet query (accel/accelerator.hpp),
// and the Whitted integrator shades the lanes as tracePrimary would, their shadow rays toward
// each light as one more packet (WhittedIntegrator::shadePrimaryPacket).
// The packet query answers every lane as the single-ray query does (up to rays through a
// triangle's edge, accel/accelerator.hpp), so the image is that of one tracePrimary per sample.
#include "accel/accelerator.hpp"
#include "trace/sample_result.hpp"
#include "trace/whitted.hpp"

namespace crossray {

// The first `count` rays (count <= kPacketSize), each clipped to [tMin, tMax]; results[i] is
// tracePrimary(rays[i], differentials[i], tMin, tMax).
void tracePrimaryPacket(const WhittedIntegrator& integrator, const Accelerator& accelerator,
                        const Ray (&rays)[kPacketSize],
                        const RayDifferentials (&differentials)[kPacketSize], int count,
                        double tMin, double tMax, SampleResult (&results)[kPacketSize],
                        RayCounts& counts);

}  // namespace crossray
