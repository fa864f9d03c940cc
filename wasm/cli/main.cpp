// spheremorph: the command line of the SphereMorph core.
//
//   spheremorph inspect FILE [--json]        what the loader sees in a character
//   spheremorph convert IN OUT.glb           round trip through the Character (GLB export)
//   spheremorph suggest-pairs A B            a major-joint pairing {"pairs": [[a, b], ...]}
//   spheremorph check-pairs A B --pairs P.json
//                                            validates a pairing against both segment trees
//                                            (pairing/major_pairs.h); prints the major tree
//   spheremorph align A B --pairs P.json [--alpha X] [--beta X] [--gamma X] [--piecewise] [--json] [--spheres OUT.glb]
//                                            stages 3–4: merges the spheres of unpaired joints and
//                                            aligns every pair (Alg. 6, or piece-wise); JSON figures,
//                                            OUT.glb with nodes A:<joint>, B:<joint>
//   spheremorph morph A B --pairs P.json [-o OUT.glb] [--simplify] [--piecewise] [--alpha X] [--beta X] [--gamma X] [--json]
//                                            stages 3–5: aligns, then the compatible remesh (the
//                                            common mesh of both characters); JSON figures;
//                                            OUT.glb: A's side, B's alongside (io/morph_glb.h)
//   spheremorph generate DIR                 writes the built-in characters DIR/<id>.glb
//   spheremorph segment FILE [--json] [--glb OUT.glb] [--field dominant|sum] [--crease λ]
//                          [--smooth N] [--snap κ] [--keep-share s] [--boundary mincut|levelset]
//                          [--epsilon ε] [--cut-crease λ] [--band N] [--crossing-radius r]
//                                            stage 1: segments by skinning weights (JSON with
//                                            --json; OUT.glb coloured by segment; options of
//                                            sm::SegmentOptions)
//   spheremorph param FILE [--single-sphere] [--json] [--spheres OUT.glb]
//                                            stage 2: one bijective sphere per segment (or one
//                                            for the whole character); figures of ch. 7.1
//   spheremorph bench [STAGE] [FILE...]      timings per stage (see bench.h)
//
// FILE may be a .glb/.gltf path or builtin:<id> (biped, quadruped, hexapod). Any failure prints
// "error: <what, where>" on stderr and exits with status 2.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "align/align_json.h"
#include "io/morph_glb.h"
#include "remesh/morph.h"
#include "bench.h"
#include "builtin/builtin.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "io/gltf_load.h"
#include "io/gltf_save.h"
#include "io/summary.h"
#include "pairing/major_pairs.h"
#include "pairing/suggest_pairs.h"
#include "segment/segment.h"
#include "segment/segment_json.h"
#include "sphere/parameterize.h"
#include "sphere/sphere_json.h"
#include "io/spheres_glb.h"

namespace {

constexpr const char* kUsage =
    "usage: spheremorph inspect FILE [--json] | convert IN OUT.glb | suggest-pairs A B | "
    "check-pairs A B --pairs P.json | align A B --pairs P.json [--alpha X] [--beta X] [--gamma X] [--piecewise] [--json] [--spheres OUT.glb] | morph A B --pairs P.json [-o OUT.glb] [--simplify] [--piecewise] [--alpha X] [--beta X] [--gamma X] [--json] | generate DIR | segment FILE [--json] [--glb OUT.glb] [--field dominant|sum] [--crease L] "
    "[--smooth N] [--snap K] [--keep-share S] [--boundary mincut|levelset] [--epsilon E] [--cut-crease L] [--band N] [--crossing-radius R] | param FILE [--single-sphere] [--json] [--spheres OUT.glb] | "
    "bench [load|generate|segment|param] [FILE...]";

struct UsageError : sm::InputError {
  using sm::InputError::InputError;
};

// The number after a command-line option, or a UsageError naming the option.
double numberArgument(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw UsageError(option + " needs a number, not '" + text + "'");
  return x;
}

sm::Character loadArgument(const std::string& arg) {
  const std::string prefix = "builtin:";
  if (arg.rfind(prefix, 0) == 0) {
    return sm::builtinCharacter(arg.substr(prefix.size())).make();
  }
  return sm::loadGltfFile(arg);
}

sm::Pairing readPairing(const std::string& file, const sm::Character& a, const sm::Character& b) {
  std::ifstream in(file);
  if (!in) throw sm::InputError("cannot read " + file);
  const nlohmann::json text = nlohmann::json::parse(in, nullptr, false);
  if (text.is_discarded()) throw sm::InputError(file + ": not valid JSON");
  return sm::pairingFromJson(text, a.skeleton, b.skeleton);
}

// What `align` and `morph` share: A, B, --pairs P.json, --alpha X, --beta X, --gamma X, --piecewise, --json;
// `own(i)` takes the command's own option at args[i] (advancing i past its value) or says no.
struct AlignArguments {
  std::string files[2], pairsFile;
  bool json = false;
  sm::AlignOptions options;
};
AlignArguments alignArguments(const std::vector<std::string>& args, const std::string& cmd, const std::string& ownUsage,
                              const std::function<bool(std::size_t&)>& own) {
  AlignArguments x;
  int n = 0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--pairs" && i + 1 < args.size()) x.pairsFile = args[++i];
    else if (args[i] == "--json") x.json = true;
    else if (args[i] == "--piecewise") x.options.piecewise = true;
    else if (args[i] == "--alpha" && i + 1 < args.size()) x.options.boneAxis.alpha = numberArgument(args[i], args[i + 1]), ++i;
    else if (args[i] == "--beta" && i + 1 < args.size()) x.options.boneAxis.beta = numberArgument(args[i], args[i + 1]), ++i;
    else if (args[i] == "--gamma" && i + 1 < args.size()) x.options.boneAxis.gamma = numberArgument(args[i], args[i + 1]), ++i;
    else if (own(i)) continue;
    else if (n < 2 && args[i].rfind("-", 0) != 0) x.files[n++] = args[i];
    else
      throw UsageError(cmd + " takes A, B, --pairs P.json, --alpha X, --beta X, --gamma X, --piecewise, --json and " + ownUsage + " (" +
                       std::string(kUsage) + ")");
  }
  if (n != 2 || x.pairsFile.empty()) throw UsageError(cmd + " needs A, B and --pairs P.json (" + std::string(kUsage) + ")");
  return x;
}

// Stages 1–4 on the command line's two characters.
struct AlignedCharacters {
  sm::Character a, b;
  sm::SphereParameterization pa, pb;
  sm::Alignment alignment;
};
AlignedCharacters alignCharacters(const AlignArguments& x) {
  AlignedCharacters r;
  r.a = loadArgument(x.files[0]);
  r.b = loadArgument(x.files[1]);
  const sm::Pairing pairing = readPairing(x.pairsFile, r.a, r.b);
  const sm::Segmentation segA = sm::segmentCharacter(r.a), segB = sm::segmentCharacter(r.b);
  const sm::MajorPairs major = sm::validateMajorPairs(pairing, r.a, segA, r.b, segB);
  r.pa = sm::parameterizeHierarchical(r.a, segA);
  r.pb = sm::parameterizeHierarchical(r.b, segB);
  r.alignment = sm::alignCharacters(r.pa, r.pb, major, sm::placementOfB(major, r.a.skeleton, r.b.skeleton), x.options);
  return r;
}

void printHuman(const nlohmann::json& s) {
  std::cout << s["name"].get<std::string>() << ": " << s["vertices"] << " vertices (welded), "
            << s["triangles"] << " triangles, " << s["joints"] << " joints\n"
            << "  pieces " << s["pieces"] << ", holes " << s["holes"] << ", non-manifold edges "
            << s["non_manifold_edges"] << ", genus " << s["genus"] << "\n"
            << "  materials " << s["materials"] << ", textures " << s["textures"]
            << ", accessories " << s["accessories"].size() << "\n  clips:";
  for (const auto& c : s["clips"]) std::cout << " " << c["name"].get<std::string>() << " (" << c["duration"] << " s)";
  std::cout << "\n";
  for (const auto& w : s["report"]["warnings"]) std::cout << "  warning: " << w.get<std::string>() << "\n";
}

int run(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError(kUsage);
  const std::string& cmd = args[0];
  if (cmd == "inspect") {
    bool json = false;
    std::string file;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--json") json = true;
      else if (file.empty()) file = args[i];
      else throw UsageError("inspect takes one FILE (" + std::string(kUsage) + ")");
    }
    if (file.empty()) throw UsageError("inspect needs a FILE (" + std::string(kUsage) + ")");
    nlohmann::json s = sm::summarize(loadArgument(file));
    if (json) std::cout << s.dump() << "\n";
    else printHuman(s);
    return 0;
  }
  if (cmd == "convert") {
    if (args.size() != 3) throw UsageError("convert needs IN and OUT.glb (" + std::string(kUsage) + ")");
    sm::saveGlbFile(loadArgument(args[1]), args[2]);
    return 0;
  }
  if (cmd == "suggest-pairs") {
    if (args.size() != 3) throw UsageError("suggest-pairs needs A and B (" + std::string(kUsage) + ")");
    sm::Character a = loadArgument(args[1]);
    sm::Character b = loadArgument(args[2]);
    sm::Pairing p = sm::suggestPairs(a, b);
    // Fitted to the segment trees when both can be segmented, so that stages 3–4 accept it.
    try {
      p = sm::fitPairingToSegments(p, a, sm::segmentCharacter(a), b, sm::segmentCharacter(b));
    } catch (const sm::InputError&) {
    }
    std::cout << sm::pairingToJson(p, a.skeleton, b.skeleton).dump() << "\n";
    return 0;
  }
  if (cmd == "check-pairs") {
    std::string files[2], pairsFile;
    int n = 0;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--pairs" && i + 1 < args.size()) pairsFile = args[++i];
      else if (n < 2 && args[i].rfind("--", 0) != 0) files[n++] = args[i];
      else throw UsageError("check-pairs takes A, B and --pairs P.json (" + std::string(kUsage) + ")");
    }
    if (n != 2 || pairsFile.empty())
      throw UsageError("check-pairs needs A, B and --pairs P.json (" + std::string(kUsage) + ")");
    const sm::Character a = loadArgument(files[0]);
    const sm::Character b = loadArgument(files[1]);
    const sm::Pairing pairing = readPairing(pairsFile, a, b);
    const sm::Segmentation segA = sm::segmentCharacter(a), segB = sm::segmentCharacter(b);
    const sm::MajorPairs major = sm::validateMajorPairs(pairing, a, segA, b, segB);
    nlohmann::json out = {{"ok", true}};
    out.update(sm::majorPairsToJson(major, a.skeleton, segA, b.skeleton, segB));
    std::cout << out.dump() << "\n";
    return 0;
  }
  if (cmd == "align") {
    std::string spheres;
    const AlignArguments x = alignArguments(args, "align", "--spheres OUT.glb", [&](std::size_t& i) {
      if (args[i] != "--spheres" || i + 1 >= args.size()) return false;
      spheres = args[++i];
      return true;
    });
    const bool json = x.json;
    const sm::AlignOptions& options = x.options;
    const AlignedCharacters r = alignCharacters(x);
    const sm::Character &a = r.a, &b = r.b;
    const sm::Alignment& alignment = r.alignment;
    const nlohmann::json j = sm::alignmentToJson(alignment, options, a.skeleton, b.skeleton);
    if (json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << a.name << " / " << b.name << " (" << j["mode"].get<std::string>() << "): " << alignment.pairs.size()
                << " major spheres, inverted after merge " << alignment.invertedAfterMerge << ", after alignment "
                << alignment.invertedAfterAlignment << ", boundary gap " << alignment.boundaryGapMax << " rad, "
                << alignment.seconds << " s\n";
      for (const auto& s : j["spheres"])
        std::cout << "  " << s["joint_a"].get<std::string>() << " / " << s["joint_b"].get<std::string>() << ": cost "
                  << s["cost"] << ", bone-axis angle " << s["bone_axis_angle"] << ", RBF max "
                  << s["rbf_max_displacement"] << "\n";
    }
    if (!spheres.empty()) sm::writeFileBytes(sm::alignedSpheresGlb(alignment, a.skeleton, b.skeleton), spheres);
    return 0;
  }
  if (cmd == "morph") {
    std::string output;
    bool simplify = false;
    const sm::Stopwatch watch;
    const AlignArguments x = alignArguments(args, "morph", "-o OUT.glb and --simplify", [&](std::size_t& i) {
      if (args[i] == "--simplify") return simplify = true;
      if (args[i] != "-o" || i + 1 >= args.size()) return false;
      output = args[++i];
      return true;
    });
    const bool json = x.json;
    const sm::AlignOptions& options = x.options;
    const AlignedCharacters r = alignCharacters(x);
    const sm::Character &a = r.a, &b = r.b;
    const sm::SphereParameterization &pa = r.pa, &pb = r.pb;
    const sm::Alignment& alignment = r.alignment;
    sm::MorphOptions morphOptions;
    morphOptions.simplify = simplify;
    const sm::Morph morph = sm::morphCharacters(alignment, a, pa, b, pb, morphOptions);
    nlohmann::json j = sm::morphToJson(morph, alignment);
    if (!output.empty()) sm::writeFileBytes(sm::morphGlb(morph.common, a, pa, b, pb, alignment.placement), output);
    j["mode"] = options.piecewise ? "piecewise" : "hierarchical";
    j["align_seconds"] = alignment.seconds;
    j["seconds"] = watch.seconds();
    if (json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << a.name << " / " << b.name << " (" << j["mode"].get<std::string>() << "): common mesh "
                << j["common_vertices"] << " vertices, " << j["common_triangles"] << " triangles, Hausdorff A "
                << j["hausdorff_a"] << ", B " << j["hausdorff_b"] << " of the diagonals, " << j["seconds"] << " s\n";
    }
    return 0;
  }
  if (cmd == "generate") {
    if (args.size() != 2) throw UsageError("generate needs DIR (" + std::string(kUsage) + ")");
    std::error_code ec;
    std::filesystem::create_directories(args[1], ec);
    if (ec) throw sm::InputError("cannot create directory " + args[1] + ": " + ec.message());
    for (const sm::BuiltinInfo& b : sm::builtinCharacters()) {
      const std::string path = args[1] + "/" + b.id + ".glb";
      sm::saveGlbFile(b.make(), path);
      std::cout << path << "\n";
    }
    return 0;
  }
  if (cmd == "segment") {
    bool json = false;
    std::string file, glb;
    sm::SegmentOptions options;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--json") json = true;
      else if (args[i] == "--glb" && i + 1 < args.size()) glb = args[++i];
      else if (args[i] == "--crease" && i + 1 < args.size()) options.smoothing.crease = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--smooth" && i + 1 < args.size()) options.smoothing.iterations = static_cast<int>(numberArgument(args[i], args[i + 1])), ++i;
      else if (args[i] == "--snap" && i + 1 < args.size()) options.smoothing.snap = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--keep-share" && i + 1 < args.size()) options.keepShare = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--epsilon" && i + 1 < args.size()) options.cut.epsilon = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--cut-crease" && i + 1 < args.size()) options.cut.crease = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--band" && i + 1 < args.size()) options.bandRings = static_cast<int>(numberArgument(args[i], args[i + 1])), ++i;
      else if (args[i] == "--crossing-radius" && i + 1 < args.size()) options.cut.crossingRadius = numberArgument(args[i], args[i + 1]), ++i;
      else if (args[i] == "--boundary" && i + 1 < args.size()) {
        const std::string b = args[++i];
        if (b != "mincut" && b != "levelset") throw UsageError("--boundary takes mincut or levelset");
        options.boundary = b == "levelset" ? sm::SegmentOptions::Boundary::LevelSet : sm::SegmentOptions::Boundary::MinCut;
      }
      else if (args[i] == "--field" && i + 1 < args.size()) {
        const std::string f = args[++i];
        if (f != "dominant" && f != "sum") throw UsageError("--field takes dominant or sum");
        options.cutField = f == "sum" ? sm::SegmentOptions::CutField::SubtreeSum : sm::SegmentOptions::CutField::Dominant;
      }
      else if (file.empty() && args[i].rfind("--", 0) != 0) file = args[i];
      else throw UsageError("segment takes one FILE, --json and --glb OUT.glb (" + std::string(kUsage) + ")");
    }
    if (file.empty()) throw UsageError("segment needs a FILE (" + std::string(kUsage) + ")");
    const sm::Character character = loadArgument(file);
    const sm::Segmentation seg = sm::segmentCharacter(character, options);
    const nlohmann::json s = sm::segmentationToJson(seg, character.skeleton);
    if (json) {
      std::cout << s.dump() << "\n";
    } else {
      std::cout << character.name << ": " << seg.segments.size() << " segments, tree valid "
                << (seg.treeValid ? "yes" : "no") << ", boundary balance " << seg.boundaryBalance
                << " (naive " << seg.boundaryBalanceNaive << "), zigzag " << seg.zigzag << ", "
                << seg.reparented.size() << " re-parentings, " << seg.seconds << " s\n";
      for (const auto& g : s["segments"])
        std::cout << "  " << g["joint"].get<std::string>() << " <- "
                  << (g["parent_joint"].is_null() ? std::string("(root)") : g["parent_joint"].get<std::string>())
                  << ": " << g["triangles"] << " triangles, " << g["type"].get<std::string>() << "\n";
    }
    if (!glb.empty()) sm::saveGlbFile(sm::segmentationPreview(character, seg), glb);
    return 0;
  }
  if (cmd == "param") {
    bool json = false, single = false;
    std::string file, spheres;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--json") json = true;
      else if (args[i] == "--single-sphere") single = true;
      else if (args[i] == "--spheres" && i + 1 < args.size()) spheres = args[++i];
      else if (file.empty() && args[i].rfind("--", 0) != 0) file = args[i];
      else throw UsageError("param takes one FILE, --single-sphere, --json and --spheres OUT.glb (" + std::string(kUsage) + ")");
    }
    if (file.empty()) throw UsageError("param needs a FILE (" + std::string(kUsage) + ")");
    const sm::Character character = loadArgument(file);
    sm::SphereParamOptions po;
    const sm::SphereParameterization p =
        single ? sm::parameterizeSingleSphere(character, po)
               : sm::parameterizeHierarchical(character, sm::segmentCharacter(character), po);
    const nlohmann::json j = sm::sphereParameterizationToJson(p, character.skeleton);
    if (json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << character.name << " (" << j["mode"].get<std::string>() << "): " << p.spheres.size()
                << " spheres, " << p.totals.inverted << " inverted, area within 2: " << p.totals.areaWithin2
                << ", within 1: " << p.totals.areaWithin1 << ", median |area|: " << p.totals.areaMedianAbs
                << ", mean |angle|: " << p.totals.angleMeanAbs << ", " << p.seconds << " s ("
                << p.trianglesPerSecond << " triangles/s)\n";
    }
    if (!spheres.empty()) sm::writeFileBytes(sm::spheresGlb(p, character.skeleton), spheres);
    return 0;
  }
  if (cmd == "bench") return smcli::bench({args.begin() + 1, args.end()});
  throw UsageError("unknown command '" + cmd + "' (" + std::string(kUsage) + ")");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return run(args);
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "error: unknown failure\n";
  }
  return 2;
}
