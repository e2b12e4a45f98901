// The Embree half of a ray-tracer comparison on the same rays, triangles and cores: reads the
// file `ray-file` writes (tools/src/bin/ray_file.rs), builds Embree's BVH over the triangles and
// traces every ray any-hit at t_max = 0.5 m and unbounded (rtcOccluded1, and rtcOccluded16 on
// 16 consecutive rays: a pixel's own, sharing an origin) and closest-hit unbounded
// (rtcIntersect1), over all hardware threads, each the median of five runs.
//
//   g++ -O3 -march=native -std=c++17 tools/embree/bench_embree.cpp -lembree3 -lpthread \
//       -o /tmp/bench_embree && /tmp/bench_embree /tmp/rays.bin
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>
#include <vector>

struct Ray { float o[3], d[3]; };

static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int main(int argc, char** argv) {
    if (argc != 2) { std::fprintf(stderr, "usage: bench_embree RAYS.bin\n"); return 2; }
    std::ifstream f(argv[1], std::ios::binary);
    char magic[8];
    uint32_t ntri = 0, nray = 0;
    f.read(magic, 8);
    f.read(reinterpret_cast<char*>(&ntri), 4);
    f.read(reinterpret_cast<char*>(&nray), 4);
    if (!f || std::memcmp(magic, "SSGIRAYS", 8) != 0) { std::fprintf(stderr, "not a ray file\n"); return 1; }
    std::vector<float> tris(9 * size_t(ntri));
    std::vector<Ray> rays(nray);
    f.read(reinterpret_cast<char*>(tris.data()), tris.size() * 4);
    f.read(reinterpret_cast<char*>(rays.data()), rays.size() * sizeof(Ray));
    if (!f) { std::fprintf(stderr, "short ray file\n"); return 1; }

    RTCDevice device = rtcNewDevice(nullptr);
    double t0 = now();
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 3 * size_t(ntri)));
    unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, ntri));
    std::memcpy(v, tris.data(), tris.size() * 4);
    for (unsigned k = 0; k < 3 * ntri; ++k) idx[k] = k;
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    double build = now() - t0;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::printf("embree %d.%d.%d: %u triangles, %u rays, %u threads, BVH build %.1f ms\n",
                RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, ntri, nray, threads, build * 1e3);

    // Run `body(first, last)` over blocks of 4096 rays (a multiple of 16) on all threads.
    auto parallel = [&](auto body) {
        std::atomic<size_t> next{0};
        std::vector<std::thread> pool;
        std::atomic<size_t> hits{0};
        for (unsigned t = 0; t < threads; ++t)
            pool.emplace_back([&] {
                size_t mine = 0;
                for (;;) {
                    size_t a = next.fetch_add(4096);
                    if (a >= nray) break;
                    mine += body(a, std::min<size_t>(a + 4096, nray));
                }
                hits += mine;
            });
        for (auto& th : pool) th.join();
        return size_t(hits);
    };
    auto time = [&](const char* what, auto body) {
        std::vector<double> runs;
        size_t hits = 0;
        for (int r = 0; r < 5; ++r) {
            double s = now();
            hits = parallel(body);
            runs.push_back(now() - s);
        }
        std::sort(runs.begin(), runs.end());
        std::printf("embree %s: %.1f Mrays/s (median of 5: %.3f s), %.2f %% hit\n", what,
                    nray / runs[2] / 1e6, runs[2], 100.0 * hits / nray);
    };
    auto occluded1 = [&](float tfar) {
        return [&, tfar](size_t a, size_t b) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            size_t hits = 0;
            for (size_t k = a; k < b; ++k) {
                RTCRay r;
                r.org_x = rays[k].o[0]; r.org_y = rays[k].o[1]; r.org_z = rays[k].o[2];
                r.dir_x = rays[k].d[0]; r.dir_y = rays[k].d[1]; r.dir_z = rays[k].d[2];
                r.tnear = 0.0f; r.tfar = tfar; r.mask = ~0u; r.flags = 0; r.time = 0.0f;
                rtcOccluded1(scene, &ctx, &r);
                hits += r.tfar < 0.0f;
            }
            return hits;
        };
    };
    auto occluded16 = [&](float tfar) {
        return [&, tfar](size_t a, size_t b) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
            size_t hits = 0;
            for (size_t k = a; k < b; k += 16) {
                alignas(64) RTCRay16 r;
                alignas(64) int valid[16];
                for (int l = 0; l < 16; ++l) {
                    size_t i = k + l;
                    valid[l] = i < b ? -1 : 0;
                    size_t j = i < b ? i : a;
                    r.org_x[l] = rays[j].o[0]; r.org_y[l] = rays[j].o[1]; r.org_z[l] = rays[j].o[2];
                    r.dir_x[l] = rays[j].d[0]; r.dir_y[l] = rays[j].d[1]; r.dir_z[l] = rays[j].d[2];
                    r.tnear[l] = 0.0f; r.tfar[l] = tfar; r.mask[l] = ~0u; r.flags[l] = 0; r.time[l] = 0.0f;
                }
                rtcOccluded16(valid, scene, &ctx, &r);
                for (int l = 0; l < 16; ++l) hits += valid[l] && r.tfar[l] < 0.0f;
            }
            return hits;
        };
    };
    float inf = std::numeric_limits<float>::infinity();
    time("any-hit t_max 0.5 (rtcOccluded1)", occluded1(0.5f));
    time("any-hit t_max 0.5 (rtcOccluded16)", occluded16(0.5f));
    time("any-hit unbounded (rtcOccluded1)", occluded1(inf));
    time("any-hit unbounded (rtcOccluded16)", occluded16(inf));
    time("closest-hit unbounded (rtcIntersect1)", [&](size_t a, size_t b) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        size_t hits = 0;
        for (size_t k = a; k < b; ++k) {
            RTCRayHit rh;
            RTCRay& r = rh.ray;
            r.org_x = rays[k].o[0]; r.org_y = rays[k].o[1]; r.org_z = rays[k].o[2];
            r.dir_x = rays[k].d[0]; r.dir_y = rays[k].d[1]; r.dir_z = rays[k].d[2];
            r.tnear = 0.0f; r.tfar = inf; r.mask = ~0u; r.flags = 0; r.time = 0.0f;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
        return hits;
    });
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    return 0;
}
