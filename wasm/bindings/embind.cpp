// Embind bindings: the only file that sees Emscripten. The page's worker owns one Core; bulk
// bytes come in as a Uint8Array, answers go out as JSON strings ({"ok": true, ...} or
// {"ok": false, "error": "..."}), so no C++ exception ever reaches JavaScript.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "align/align_json.h"
#include "align/hierarchical_alignment.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "io/gltf_load.h"
#include "io/morph_glb.h"
#include "io/summary.h"
#include "pairing/major_pairs.h"
#include "pairing/suggest_pairs.h"
#include "remesh/morph.h"
#include "segment/segment.h"
#include "segment/segment_json.h"
#include "sphere/parameterize.h"
#include "sphere/sphere_json.h"
#include "sphere/sphere_metrics.h"

namespace {

using nlohmann::json;

std::string failure(const std::string& message) {
  return json{{"ok", false}, {"error", message}}.dump();
}

template <typename F>
std::string guarded(F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return failure("out of memory");
  } catch (const std::exception& e) {
    return failure(e.what());
  } catch (...) {
    return failure("unknown failure");
  }
}

class Core {
 public:
  /// Parses a glTF file into slot "A" or "B". The slot keeps its previous character on failure.
  /// `progress` is called as progress(stage, fraction).
  std::string load(const std::string& slot, const emscripten::val& bytes, const std::string& name,
                   const emscripten::val& progress) {
    return guarded([&] {
      Slot& target = slotOf(slot);
      const std::vector<uint8_t> data = emscripten::convertJSArrayToNumberVector<uint8_t>(bytes);
      sm::Character c = sm::loadGltf(data, name, {}, progressOf(progress));
      json summary = sm::summarize(c);
      target.character = std::move(c);
      target.segmentation.reset();
      target.param.reset();
      alignment_.reset();  // it aligned the previous character
      return json{{"ok", true}, {"summary", summary}}.dump();
    });
  }

  /// Segments the character in `slot` by its skinning weights (stage 1). Answers
  /// {"ok": true, "segmentation": <spheremorph segment --json>} and keeps the result for
  /// segmentMesh; a character that cannot be segmented gives {"ok": false, "error": ...}.
  std::string segment(const std::string& slot, const emscripten::val& progress) {
    return guarded([&] {
      const sm::Character& c = loaded(slot);
      sm::Segmentation seg = sm::segmentCharacter(c, {}, progressOf(progress));
      json j = sm::segmentationToJson(seg, c.skeleton);
      Slot& target = slotOf(slot);
      target.segmentation = std::move(seg);
      target.param.reset();  // it covered the previous segmentation
      alignment_.reset();
      return json{{"ok", true}, {"segmentation", j}}.dump();
    });
  }

  /// The refined mesh of the last segmentation of `slot`, as fresh typed arrays (copies):
  /// {positions: Float32Array(3V), indices: Uint32Array(3T), triangleSegment: Int32Array(T),
  ///  skinJoints: Uint16Array(4V), skinWeights: Float32Array(4V)} (the 4 largest influences,
  /// renormalized), or null if there is none.
  emscripten::val segmentMesh(const std::string& slot) {
    const std::optional<sm::Segmentation>& seg = slotOf(slot).segmentation;
    if (!seg) return emscripten::val::null();
    return meshArrays(seg->mesh, seg->skin, seg->triangleSegment);
  }

  /// Stage 2 on the last segmentation of `slot`: one sphere per segment (parameterizeHierarchical).
  /// Answers {"ok": true, "param": <spheremorph param --json>} and keeps the result for
  /// sphereMesh and paramMesh; {"ok": false, "error": ...} when the slot has no segmentation or
  /// the parameterization fails. Progress: stage "sphere <joint name>", fraction of all triangles.
  std::string param(const std::string& slot, const emscripten::val& progress) {
    return guarded([&] {
      const sm::Character& c = loaded(slot);
      Slot& target = slotOf(slot);
      if (!target.segmentation) {
        throw sm::InputError("character " + slot + " has no segmentation to parameterize (segment it first)");
      }
      target.param.reset();
      alignment_.reset();  // it aligned the previous spheres
      return keepParam(target, c, sm::parameterizeHierarchical(c, *target.segmentation, {}, progressOf(progress)));
    });
  }

  /// Stage 2 in the single-sphere baseline: the whole character of `slot` as one sphere
  /// (parameterizeSingleSphere; needs no segmentation). Answers like param, with "mode":
  /// "single-sphere", and keeps the result for sphereMesh (segment 0) and paramMesh in place of
  /// the last param; {"ok": false, "error": ...} for a character that is not one closed genus-0
  /// surface. Progress: stage "sphere (single)".
  std::string paramSingle(const std::string& slot, const emscripten::val& progress) {
    return guarded([&] {
      const sm::Character& c = loaded(slot);
      Slot& target = slotOf(slot);
      target.param.reset();
      alignment_.reset();
      return keepParam(target, c, sm::parameterizeSingleSphere(c, {}, progressOf(progress)));
    });
  }

  /// Segment `segment`'s sphere of the last parameterization of `slot`, as fresh typed arrays:
  /// {sphere: Float32Array(3V) unit vectors in the sphere frame, positions: Float32Array(3V) bind
  ///  positions, frame: Float32Array(9) column-major (bind direction = frame · sphere point),
  ///  ownIndices: Uint32Array(3·own), areaDistortion: Float32Array(own) Eq. 7.2 per own triangle
  ///  (±Infinity for a triangle of zero area on one side), shieldIndices, capIndices:
  ///  Uint32Array (the children's shield fans and the parent-side cap)}, all indices local to
  /// the sphere; null without a parameterization or for a segment out of range.
  emscripten::val sphereMesh(const std::string& slot, int segment) {
    const std::optional<sm::SphereParameterization>& p = slotOf(slot).param;
    if (!p || segment < 0 || segment >= static_cast<int>(p->spheres.size())) return emscripten::val::null();
    using Role = sm::SegmentSphere::TriangleRole;
    const sm::SegmentSphere& s = p->spheres[segment];
    std::vector<uint32_t> own, shield, cap;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      std::vector<uint32_t>& to = s.triangleRole[t] == Role::Own ? own : s.triangleRole[t] == Role::Shield ? shield : cap;
      to.insert(to.end(), {uint32_t(s.triangles[t][0]), uint32_t(s.triangles[t][1]), uint32_t(s.triangles[t][2])});
    }
    const std::vector<double> distortion = sm::areaDistortions(s);
    std::vector<float> frame(s.frame.data(), s.frame.data() + 9);  // Eigen stores column-major
    emscripten::val out = emscripten::val::object();
    out.set("sphere", copyOut("Float32Array", flatten(s.sphere)));
    out.set("positions", copyOut("Float32Array", flatten(s.position)));
    out.set("frame", copyOut("Float32Array", frame));
    out.set("ownIndices", copyOut("Uint32Array", own));
    out.set("areaDistortion", copyOut("Float32Array", std::vector<float>(distortion.begin(), distortion.end())));
    out.set("shieldIndices", copyOut("Uint32Array", shield));
    out.set("capIndices", copyOut("Uint32Array", cap));
    return out;
  }

  /// The surface the last parameterization of `slot` covers (the refined mesh with its chords
  /// split), as segmentMesh gives it, plus areaDistortion: Float32Array(T), per triangle the Eq. 7.2
  /// area distortion on its segment's sphere (NaN for a triangle no sphere owns); null without a
  /// parameterization.
  emscripten::val paramMesh(const std::string& slot) {
    const std::optional<sm::SphereParameterization>& p = slotOf(slot).param;
    if (!p) return emscripten::val::null();
    std::vector<float> distortion(p->mesh.triangles.size(), std::numeric_limits<float>::quiet_NaN());
    for (const sm::SegmentSphere& s : p->spheres) {
      const std::vector<double> d = sm::areaDistortions(s);  // own triangles, in order
      std::size_t k = 0;
      for (std::size_t t = 0; t < s.triangles.size(); ++t) {
        if (s.triangleRole[t] == sm::SegmentSphere::TriangleRole::Own) distortion[s.triangleSource[t]] = float(d[k++]);
      }
    }
    emscripten::val out = meshArrays(p->mesh, p->skin, p->triangleSegment);
    out.set("areaDistortion", copyOut("Float32Array", distortion));
    return out;
  }

  /// A suggested pairing between the characters in slots A and B: {"ok": true, "pairing": {...}}.
  /// When both slots are segmented it is fitted to their segment trees (fitPairingToSegments, as
  /// `spheremorph suggest-pairs` does): the root segments' joints first, then the skeleton
  /// suggestion's pairs that stages 3–4 accept, so checkPairs accepts it. Otherwise the skeleton
  /// suggestion, the main roots first.
  std::string suggestPairs() {
    return guarded([&] {
      requireBoth();
      const sm::Character &a = *a_.character, &b = *b_.character;
      sm::Pairing p = sm::suggestPairs(a, b);
      if (a_.segmentation && b_.segmentation) p = sm::fitPairingToSegments(p, a, *a_.segmentation, b, *b_.segmentation);
      return json{{"ok", true}, {"pairing", sm::pairingToJson(p, a.skeleton, b.skeleton)}}.dump();
    });
  }

  /// Checks a pairing (its text form) against slots A and B. With both slots segmented, for
  /// stages 3–4 (validateMajorPairs: every paired joint owns a segment, the root segments paired,
  /// ancestry kept on the segment trees): {"ok": true, "pairs": N, "major_tree": [...]}
  /// (majorPairsToJson, as `spheremorph check-pairs`); otherwise only that the names are joints
  /// of A and B, each used once: {"ok": true, "pairs": N}. A refusal is {"ok": false, "error":
  /// "<the pair and the reason>", "pair": the index of that pair in the pairing, or -1}.
  std::string checkPairs(const std::string& pairingJson) {
    return guarded([&] {
      requireBoth();
      json j = json::parse(pairingJson, nullptr, false);
      if (j.is_discarded()) throw sm::InputError("pairing is not valid JSON");
      const sm::Character &a = *a_.character, &b = *b_.character;
      try {
        sm::Pairing p = sm::pairingFromJson(j, a.skeleton, b.skeleton);
        if (!a_.segmentation || !b_.segmentation) return json{{"ok", true}, {"pairs", p.pairs.size()}}.dump();
        const sm::MajorPairs major = sm::validateMajorPairs(p, a, *a_.segmentation, b, *b_.segmentation);
        json out = {{"ok", true}};
        out.update(sm::majorPairsToJson(major, a.skeleton, *a_.segmentation, b.skeleton, *b_.segmentation));
        return out.dump();
      } catch (const sm::PairingError& e) {
        return json{{"ok", false}, {"error", e.what()}, {"pair", e.pair}}.dump();
      }
    });
  }

  /// Stages 3–4 on slots A and B: merges their spheres by the pairing (its text form, validated
  /// by validateMajorPairs) and aligns them (alignCharacters) with options {"alpha", "beta",
  /// "piecewise"} (each optional; defaults 0.8, 0.2, false). Needs both slots segmented and
  /// parameterized hierarchically (Parameterize, not the single sphere). Answers {"ok": true,
  /// "align": <spheremorph align --json>} and keeps the result for alignSpheres, or {"ok": false,
  /// "error": ...} (a missing stage, bad options, an invariant the alignment broke) keeping the
  /// previous result; a refused pairing answers as checkPairs does, with "pair". Progress: stages "merge A", "merge B", "align". Cost: that of the CLI.
  std::string align(const std::string& pairingJson, const std::string& optionsJson, const emscripten::val& progress) {
    return guarded([&] {
      const sm::AlignOptions options = alignOptionsFrom(optionsObject(optionsJson, "align options"));
      if (std::optional<std::string> refusal = alignSlots(pairingJson, options, progress)) return *refusal;
      json out = sm::alignmentToJson(*alignment_, options, a_.character->skeleton, b_.character->skeleton);
      return json{{"ok", true}, {"align", out}}.dump();
    });
  }

  /// Stages 3–5 on slots A and B: aligns them as align does (same needs, options and refusals),
  /// then builds their morph (sm::morphCharacters; options also {"simplify": true|false}, default
  /// true: the page draws the simplified common mesh) and keeps its GLB (io/morph_glb.h) for
  /// takeMorphGlb. Answers {"ok": true, "morph": <spheremorph morph --json>, with "glb_bytes"}.
  /// Progress: stages "merge A", "merge B", "align", "remesh", "simplify", "measure", "write".
  std::string morph(const std::string& pairingJson, const std::string& optionsJson, const emscripten::val& progress) {
    return guarded([&] {
      const sm::Stopwatch watch;
      const json given = optionsObject(optionsJson, "morph options");
      const sm::AlignOptions options = alignOptionsFrom(given);
      sm::MorphOptions morphOptions;
      morphOptions.simplify = booleanOption(given, "simplify", true);
      morphGlb_.clear();
      if (std::optional<std::string> refusal = alignSlots(pairingJson, options, progress)) return *refusal;
      const sm::Character &a = *a_.character, &b = *b_.character;
      const sm::SphereParameterization &pa = *a_.param, &pb = *b_.param;
      const sm::ProgressFn report = progressOf(progress);
      const sm::Morph m = sm::morphCharacters(*alignment_, a, pa, b, pb, morphOptions, report);
      sm::report(report, "write", 0);
      std::vector<uint8_t> glb = sm::morphGlb(m.common, a, pa, b, pb, alignment_->placement);
      sm::report(report, "write", 1);
      json j = sm::morphToJson(m, *alignment_);
      j["mode"] = options.piecewise ? "piecewise" : "hierarchical";
      j["align_seconds"] = alignment_->seconds;
      j["glb_bytes"] = glb.size();
      j["seconds"] = watch.seconds();
      morphGlb_ = std::move(glb);
      return json{{"ok", true}, {"morph", j}}.dump();
    });
  }

  /// The GLB of the last morph as a fresh Uint8Array, handed over once (the core lets go of it);
  /// null when there is none.
  emscripten::val takeMorphGlb() {
    if (morphGlb_.empty()) return emscripten::val::null();
    emscripten::val out = copyOut("Uint8Array", morphGlb_);
    std::vector<uint8_t>().swap(morphGlb_);
    return out;
  }

  /// Pair `pair`'s spheres of the last alignment (in alignSpheres' pairing order), in the pair's
  /// frame (A's sphere frame), as fresh typed arrays: {frame: Float32Array(9) column-major, A's
  /// sphere frame (bind direction = frame · point), a: side, b: side}, per side {before:
  /// Float32Array(3V) the merged sphere after the rigid alignment (rotation · merged point), before
  /// the exact alignment; beforeIndices: Uint32Array its own triangles; beforeBoundary: Uint32Array
  /// vertex pairs, the edges of its boundary loops (parent loop, shields' loops); after,
  /// afterIndices, afterBoundary: the same after the exact alignment (with the other side's
  /// boundary vertices inserted)}; null without an alignment or for a pair out of range.
  emscripten::val alignSpheres(int pair) {
    if (!alignment_ || pair < 0 || pair >= static_cast<int>(alignment_->pairs.size())) return emscripten::val::null();
    const sm::AlignedPair& ap = alignment_->pairs[pair];
    const sm::SegmentSphere& frameOf = ap.a.merged.sphere;
    std::vector<float> frame(frameOf.frame.data(), frameOf.frame.data() + 9);  // Eigen stores column-major
    emscripten::val out = emscripten::val::object();
    out.set("frame", copyOut("Float32Array", frame));
    out.set("a", alignedSide(ap.a));
    out.set("b", alignedSide(ap.b));
    return out;
  }

 private:
  /// A character slot: the loaded character, its last segmentation and that one's spheres.
  struct Slot {
    std::optional<sm::Character> character;
    std::optional<sm::Segmentation> segmentation;
    std::optional<sm::SphereParameterization> param;  // of `segmentation`, or the single sphere
  };

  /// Stages 3–4 on slots A and B (see align): keeps the alignment in alignment_ and answers
  /// nothing, or answers the refusal of the pairing ({"ok": false, "error", "pair"}).
  std::optional<std::string> alignSlots(const std::string& pairingJson, const sm::AlignOptions& options,
                                        const emscripten::val& progress) {
    requireBoth();
    for (const Slot* s : {&a_, &b_}) {
      const std::string name = s == &a_ ? "A" : "B";
      if (!s->segmentation) throw sm::InputError("character " + name + " is not segmented (segment it first)");
      if (!s->param) throw sm::InputError("character " + name + " has no spheres (run Parameterize on " + name + " first)");
      if (s->param->mode != sm::SphereParameterization::Mode::Hierarchical) {
        throw sm::InputError("character " + name + " has a single sphere; alignment needs one sphere per segment (run Parameterize on " + name + ")");
      }
    }
    json j = json::parse(pairingJson, nullptr, false);
    if (j.is_discarded()) throw sm::InputError("pairing is not valid JSON");
    const sm::Character &a = *a_.character, &b = *b_.character;
    std::optional<sm::MajorPairs> checked;
    try {
      const sm::Pairing p = sm::pairingFromJson(j, a.skeleton, b.skeleton);
      checked = sm::validateMajorPairs(p, a, *a_.segmentation, b, *b_.segmentation);
    } catch (const sm::PairingError& e) {
      return json{{"ok", false}, {"error", e.what()}, {"pair", e.pair}}.dump();
    }
    alignment_ = sm::alignCharacters(*a_.param, *b_.param, *checked, sm::placementOfB(*checked, a.skeleton, b.skeleton), options,
                                    progressOf(progress));
    return std::nullopt;
  }
  /// The options object of a call (`text`; empty: {}), or InputError naming `what`.
  static json optionsObject(const std::string& text, const char* what) {
    json j = json::parse(text.empty() ? "{}" : text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw sm::InputError(std::string(what) + " are not a JSON object");
    return j;
  }
  /// Option `key` of `options`: a boolean, `fallback` when absent; `what` names it in the error.
  static bool booleanOption(const json& options, const char* key, bool fallback, const char* what = "option") {
    if (!options.contains(key)) return fallback;
    if (!options[key].is_boolean()) throw sm::InputError(std::string(what) + " " + key + " must be true or false");
    return options[key].get<bool>();
  }
  /// Keeps `p` (a parameterization of `c`) as the slot's and answers {"ok": true, "param": ...}.
  static std::string keepParam(Slot& target, const sm::Character& c, sm::SphereParameterization p) {
    json j = sm::sphereParameterizationToJson(p, c.skeleton);
    target.param = std::move(p);
    return json{{"ok", true}, {"param", j}}.dump();
  }
  /// AlignOptions from {"alpha", "beta", "gamma", "piecewise"} (each optional; other keys are left to the
  /// caller), validated.
  static sm::AlignOptions alignOptionsFrom(const json& j) {
    sm::AlignOptions options;
    for (auto [key, target] : {std::pair{"alpha", &options.boneAxis.alpha}, std::pair{"beta", &options.boneAxis.beta},
                               std::pair{"gamma", &options.boneAxis.gamma}}) {
      if (!j.contains(key)) continue;
      if (!j[key].is_number()) throw sm::InputError(std::string("align option ") + key + " must be a number");
      *target = j[key].get<double>();
    }
    options.piecewise = booleanOption(j, "piecewise", options.piecewise, "align option");
    options.validate();
    return options;
  }
  /// A sphere's own triangles (local vertex triples) and its boundary loops' edges (vertex pairs).
  static std::pair<std::vector<uint32_t>, std::vector<uint32_t>> ownAndBoundary(const sm::SegmentSphere& s) {
    std::vector<uint32_t> own, boundary;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      if (s.triangleRole[t] != sm::SegmentSphere::TriangleRole::Own) continue;
      own.insert(own.end(), {uint32_t(s.triangles[t][0]), uint32_t(s.triangles[t][1]), uint32_t(s.triangles[t][2])});
    }
    auto addLoop = [&](const std::vector<int>& loop) {
      for (std::size_t k = 0; loop.size() > 1 && k < loop.size(); ++k) {
        boundary.insert(boundary.end(), {uint32_t(loop[k]), uint32_t(loop[(k + 1) % loop.size()])});
      }
    };
    addLoop(s.parentLoop);
    for (const sm::SegmentSphere::Shield& shield : s.shields) addLoop(shield.loop);
    return {own, boundary};
  }
  /// One side of alignSpheres: before (rigidly aligned merged sphere) and after (exactly aligned).
  static emscripten::val alignedSide(const sm::AlignedSphere& side) {
    std::vector<sm::Vec3> before(side.merged.sphere.sphere.size());
    for (std::size_t v = 0; v < before.size(); ++v) before[v] = side.rotation * side.merged.sphere.sphere[v];
    emscripten::val out = emscripten::val::object();
    auto [beforeOwn, beforeLoops] = ownAndBoundary(side.merged.sphere);
    auto [afterOwn, afterLoops] = ownAndBoundary(side.aligned);
    out.set("before", copyOut("Float32Array", flatten(before)));
    out.set("beforeIndices", copyOut("Uint32Array", beforeOwn));
    out.set("beforeBoundary", copyOut("Uint32Array", beforeLoops));
    out.set("after", copyOut("Float32Array", flatten(side.aligned.sphere)));
    out.set("afterIndices", copyOut("Uint32Array", afterOwn));
    out.set("afterBoundary", copyOut("Uint32Array", afterLoops));
    return out;
  }
  Slot& slotOf(const std::string& slot) {
    if (slot == "A") return a_;
    if (slot == "B") return b_;
    throw sm::InputError("unknown slot '" + slot + "' (expected A or B)");
  }
  template <typename T>
  static emscripten::val copyOut(const char* type, const std::vector<T>& data) {
    // A view into WASM memory, copied at once into a JS-owned array (memory may grow later).
    return emscripten::val::global(type).new_(
        emscripten::typed_memory_view(data.size(), data.data())).template call<emscripten::val>("slice");
  }
  static std::vector<float> flatten(const std::vector<sm::Vec3>& points) {
    std::vector<float> out;
    out.reserve(3 * points.size());
    for (const sm::Vec3& p : points) out.insert(out.end(), {float(p.x()), float(p.y()), float(p.z())});
    return out;
  }
  /// A skinned mesh as fresh typed arrays: {positions, indices, triangleSegment, skinJoints,
  /// skinWeights} (see segmentMesh).
  static emscripten::val meshArrays(const sm::Mesh& m, const sm::SkinWeights& skin, const std::vector<int>& triangleSegment) {
    std::vector<uint32_t> indices;
    indices.reserve(3 * m.triangles.size());
    for (const auto& t : m.triangles) indices.insert(indices.end(), {uint32_t(t[0]), uint32_t(t[1]), uint32_t(t[2])});
    std::vector<uint16_t> joints(4 * m.positions.size(), 0);
    std::vector<float> weights(4 * m.positions.size(), 0.0f);
    for (int v = 0; v < m.vertexCount(); ++v) {
      float total = 0;
      for (int k = 0; k < 4 && skin.offsets[v] + k < skin.offsets[v + 1]; ++k) {
        joints[4 * v + k] = static_cast<uint16_t>(skin.joints[skin.offsets[v] + k]);
        total += weights[4 * v + k] = skin.weights[skin.offsets[v] + k];
      }
      for (int k = 0; k < 4; ++k) weights[4 * v + k] /= total > 0 ? total : 1.0f;
    }
    emscripten::val out = emscripten::val::object();
    out.set("positions", copyOut("Float32Array", flatten(m.positions)));
    out.set("indices", copyOut("Uint32Array", indices));
    out.set("triangleSegment", copyOut("Int32Array", triangleSegment));
    out.set("skinJoints", copyOut("Uint16Array", joints));
    out.set("skinWeights", copyOut("Float32Array", weights));
    return out;
  }
  static sm::ProgressFn progressOf(const emscripten::val& progress) {
    if (progress.typeOf().as<std::string>() != "function") return {};
    return [progress](std::string_view stage, double fraction) { progress(std::string(stage), fraction); };
  }
  const sm::Character& loaded(const std::string& slot) {
    const std::optional<sm::Character>& c = slotOf(slot).character;
    if (!c) throw sm::InputError("character " + slot + " is not loaded");
    return *c;
  }
  void requireBoth() const {
    if (!a_.character) throw sm::InputError("character A is not loaded");
    if (!b_.character) throw sm::InputError("character B is not loaded");
  }

  Slot a_, b_;
  std::optional<sm::Alignment> alignment_;  // of the slots' current spheres
  std::vector<uint8_t> morphGlb_;           // of the last morph, until taken
};

}  // namespace

EMSCRIPTEN_BINDINGS(spheremorph) {
  emscripten::class_<Core>("Core")
      .constructor<>()
      .function("load", &Core::load)
      .function("suggestPairs", &Core::suggestPairs)
      .function("checkPairs", &Core::checkPairs)
      .function("align", &Core::align)
      .function("alignSpheres", &Core::alignSpheres)
      .function("morph", &Core::morph)
      .function("takeMorphGlb", &Core::takeMorphGlb)
      .function("segment", &Core::segment)
      .function("segmentMesh", &Core::segmentMesh)
      .function("param", &Core::param)
      .function("paramSingle", &Core::paramSingle)
      .function("sphereMesh", &Core::sphereMesh)
      .function("paramMesh", &Core::paramMesh);
}
