// Suggesting major-joint pairs between two characters from joint names and skeleton topology.
//
// A pairing is a list of (joint of A, joint of B). Its text form, everywhere (page, files,
// command line), is {"pairs": [["jointOfA", "jointOfB"], ...]} with Skeleton::jointName names.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "character/character.h"
#include "common/error.h"

namespace sm {

struct Pairing {
  std::vector<std::pair<int, int>> pairs;  // joint indices of A and of B
};

/// A pairing refused by an input check (pairingFromJson, validateMajorPairs): the message names
/// the pair and the reason; `pair` is that pair's index in the pairing, or -1 when the refusal is
/// about no single pair (the roots not paired, a segmentation of another character), so that a
/// caller can mark the pair without reading the message.
class PairingError : public InputError {
 public:
  PairingError(const std::string& message, int pair) : InputError(message), pair(pair) {}
  int pair;
};

/// Proposes a pairing: the main roots are always paired first; then joints whose names and
/// places in their skeletons agree, keeping ancestry (if a_i is an ancestor of a_j then b_i is an
/// ancestor of b_j) and using each joint at most once. Deterministic.
Pairing suggestPairs(const Character& a, const Character& b);

nlohmann::json pairingToJson(const Pairing& pairing, const Skeleton& a, const Skeleton& b);

/// Parses the text form; throws InputError for a text that is not a pairing, and PairingError
/// naming the entry that is malformed, names a joint that does not exist or uses one twice.
Pairing pairingFromJson(const nlohmann::json& json, const Skeleton& a, const Skeleton& b);

}  // namespace sm
