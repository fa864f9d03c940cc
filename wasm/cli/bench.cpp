#include "bench.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "builtin/builtin.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "io/gltf_load.h"
#include "io/gltf_save.h"
#include "mesh/topology.h"
#include "segment/segment.h"
#include "sphere/parameterize.h"

namespace smcli {
namespace {

double bestSeconds(int repeats, const std::function<void()>& work) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const sm::Stopwatch watch;
    work();
    best = std::min(best, watch.seconds());
  }
  return best;
}

}  // namespace

int bench(const std::vector<std::string>& args) {
  std::string stage = "all";
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (a == "load" || a == "generate" || a == "segment" || a == "param" || a == "all") stage = a;
    else files.push_back(a);
  }
  constexpr int kRepeats = 3;
  std::printf("%-24s %-9s %9s %10s %14s\n", "input", "stage", "triangles", "seconds", "triangles/s");
  std::vector<std::pair<std::string, std::vector<uint8_t>>> inputs;
  if (stage == "generate" || stage == "all" || ((stage == "segment" || stage == "param") && files.empty())) {
    for (const sm::BuiltinInfo& b : sm::builtinCharacters()) {
      sm::Character c;
      const double s = bestSeconds(kRepeats, [&] { c = b.make(); });
      if (stage != "segment" && stage != "param")
        std::printf("%-24s %-9s %9d %10.4f %14.0f\n", ("builtin:" + b.id).c_str(), "generate",
                    c.mesh.triangleCount(), s, c.mesh.triangleCount() / s);
      if (files.empty()) inputs.emplace_back("builtin:" + b.id, sm::saveGlb(c));
    }
  }
  if (stage == "generate") return 0;
  if (files.empty()) {
    const std::filesystem::path shared = "../shared/characters";
    if (std::filesystem::is_directory(shared))
      for (const auto& e : std::filesystem::directory_iterator(shared))
        if (e.path().extension() == ".glb") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  for (const std::string& f : files) {
    if (f.rfind("builtin:", 0) == 0) {  // builtin:<id>, as every FILE argument accepts
      inputs.emplace_back(f, sm::saveGlb(sm::builtinCharacter(f.substr(8)).make()));
    } else {
      inputs.emplace_back(std::filesystem::path(f).filename().string(), sm::readFileBytes(f, sm::LoadOptions{}.maxBytes));
    }
  }
  for (const auto& [name, bytes] : inputs) {
    sm::Character c;
    const double s = bestSeconds(kRepeats, [&] {
      c = sm::loadGltf(bytes, name);
      sm::analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
    });
    const int triangles = c.mesh.triangleCount();
    if (stage == "all" || stage == "load")
      std::printf("%-24s %-9s %9d %10.4f %14.0f\n", name.c_str(), "load", triangles, s, triangles / s);
    if (stage == "all" || stage == "segment" || stage == "param") {
      try {
        sm::requireSegmentableSurface(c);
      } catch (const sm::InputError& e) {
        std::printf("%-24s %-9s %9d %10s   (cannot be segmented: %s)\n", name.c_str(), stage == "param" ? "param" : "segment",
                    triangles, "-", e.what());
        continue;
      }
      sm::Segmentation seg;
      const double t = bestSeconds(kRepeats, [&] { seg = sm::segmentCharacter(c); });
      if (stage != "param")
        std::printf("%-24s %-9s %9d %10.4f %14.0f\n", name.c_str(), "segment", triangles, t, triangles / t);
      if (stage == "segment") continue;
      // Stage 2 in both modes, best of kRepeats like every stage (seconds of the stage alone,
      // segmentation excluded; the stage is deterministic, so the figures are those of any run).
      for (const bool single : {false, true}) {
        const char* label = single ? "param-1" : "param";
        try {
          sm::SphereParameterization p;
          double best = 0;
          sm::SpherePhaseSeconds phases;  // of the fastest run
          for (int r = 0; r < kRepeats; ++r) {
            p = single ? sm::parameterizeSingleSphere(c) : sm::parameterizeHierarchical(c, seg);
            if (r == 0 || p.seconds < best) best = p.seconds, phases = p.totals.phases;
          }
          std::printf("%-24s %-9s %9d %10.4f %14.0f   area within 2: %.3f, fallbacks %d\n", name.c_str(), label,
                      p.totals.ownTriangles, best, p.totals.ownTriangles / best, p.totals.areaWithin2,
                      p.totals.fallbackInsertions);
          // Where the time goes, as shares of the stage's seconds.
          const double share = 100 / best;
          std::printf("%-24s %-9s   decimate %.0f%%, project %.0f%%, insert %.0f%%, pair relax %.0f%%, amse %.0f%%, "
                      "relax %.0f%%, untwist %.0f%%, check %.0f%%\n",
                      "", "", phases.decimate * share, phases.project * share, phases.insert * share,
                      phases.pairRelax * share, phases.amse * share, phases.relax * share, phases.untwist * share,
                      phases.check * share);
        } catch (const std::exception& e) {
          std::printf("%-24s %-9s %9d %10s   (failed: %s)\n", name.c_str(), label, triangles, "-", e.what());
        }
      }
    }
  }
  return 0;
}

}  // namespace smcli
