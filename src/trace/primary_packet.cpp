#include "trace/primary_packet.hpp"

namespace crossray {

void tracePrimaryPacket(const WhittedIntegrator& integrator, const Accelerator& accelerator,
                        const Ray (&rays)[kPacketSize],
                        const RayDifferentials (&differentials)[kPacketSize], int count,
                        double tMin, double tMax, SampleResult (&results)[kPacketSize],
                        RayCounts& counts) {
  RayPacket packet;
  for (int i = 0; i < kPacketSize; ++i) {
    packet.active[i] = i < count;
    if (!packet.active[i]) continue;
    packet.rays[i] = rays[i];
    packet.tMin[i] = tMin;
    packet.tMax[i] = tMax;
  }
  SceneHit hits[kPacketSize];
  bool found[kPacketSize];
  accelerator.intersectPacket(packet, hits, found);
  for (int i = 0; i < count; ++i) {
    if (found[i]) prefetchSurfaceRecord(accelerator.geometry(), hits[i]);
  }
  integrator.shadePrimaryPacket(rays, differentials, hits, found, count, results, counts);
}

}  // namespace crossray
