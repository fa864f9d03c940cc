// Embind bindings: the only file that sees Emscripten. The page's worker owns one Core; bulk
// bytes come in as a Uint8Array, answers go out as JSON strings ({"ok": true, ...} or
// {"ok": false, "error": "..."}), so no C++ exception ever reaches JavaScript.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/gltf_load.h"
#include "io/summary.h"
#include "pairing/suggest_pairs.h"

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
      std::optional<sm::Character>* target = slotOf(slot);
      const std::vector<uint8_t> data = emscripten::convertJSArrayToNumberVector<uint8_t>(bytes);
      sm::ProgressFn report;
      if (progress.typeOf().as<std::string>() == "function")
        report = [&progress](std::string_view stage, double fraction) {
          progress(std::string(stage), fraction);
        };
      sm::Character c = sm::loadGltf(data, name, {}, report);
      json summary = sm::summarize(c);
      *target = std::move(c);
      return json{{"ok", true}, {"summary", summary}}.dump();
    });
  }

  /// A suggested pairing between the characters in slots A and B.
  std::string suggestPairs() {
    return guarded([&] {
      requireBoth();
      sm::Pairing p = sm::suggestPairs(*a_, *b_);
      return json{{"ok", true}, {"pairing", sm::pairingToJson(p, a_->skeleton, b_->skeleton)}}.dump();
    });
  }

  /// Checks that a pairing's names are joints of A and B (each used once).
  std::string checkPairs(const std::string& pairingJson) {
    return guarded([&] {
      requireBoth();
      json j = json::parse(pairingJson, nullptr, false);
      if (j.is_discarded()) throw sm::InputError("pairing is not valid JSON");
      sm::Pairing p = sm::pairingFromJson(j, a_->skeleton, b_->skeleton);
      return json{{"ok", true}, {"pairs", p.pairs.size()}}.dump();
    });
  }

 private:
  std::optional<sm::Character>* slotOf(const std::string& slot) {
    if (slot == "A") return &a_;
    if (slot == "B") return &b_;
    throw sm::InputError("unknown slot '" + slot + "' (expected A or B)");
  }
  void requireBoth() const {
    if (!a_) throw sm::InputError("character A is not loaded");
    if (!b_) throw sm::InputError("character B is not loaded");
  }

  std::optional<sm::Character> a_, b_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(spheremorph) {
  emscripten::class_<Core>("Core")
      .constructor<>()
      .function("load", &Core::load)
      .function("suggestPairs", &Core::suggestPairs)
      .function("checkPairs", &Core::checkPairs);
}
