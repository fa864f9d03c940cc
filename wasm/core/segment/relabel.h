// Validation and relabelling of a per-triangle labelling against a label tree (reference §4.3,
// Alg. 1 "Fix Ancestral Relation" and Alg. 2 "Fix Inosculation Condition").
//
// Labels are node indices of a tree given by `parent` (-1 for the root). Two neighbouring
// triangles may carry the same label or a parent and its child; anything else would make the
// segments' adjacency a graph instead of the tree.
#pragma once

#include <array>
#include <vector>

namespace sm {

enum class LabelRelation {
  Same,
  ParentChild,  // one is the other's parent
  Descendant,   // b is a proper descendant of a's child (a is an ancestor of b's parent)
  Ancestor,     // a is a proper descendant of b's child
  Sibling,      // on different branches (neither is an ancestor of the other)
};

/// Relation of label b to label a in the tree. Cost: O(depth).
LabelRelation labelRelation(const std::vector<int>& parent, int a, int b);
/// The child of a on the path from a down to its proper descendant b (Alg. 1 FINDANCESTORCHILD).
int ancestorChild(const std::vector<int>& parent, int a, int b);
/// The nearest common ancestor of a and b (Alg. 2 FINDNEARESTCOMMONANCESTOR); -1 if the two are
/// in different trees of a forest.
int nearestCommonAncestor(const std::vector<int>& parent, int a, int b);

/// Alg. 1, one pass: for every triangle t1 and its first neighbour t2 whose label is a skip-level
/// descendant of t1's, both get the child of t1's label on the path to t2's. Tests read the old
/// labels, writes go to the new ones (as in the reference). Returns the number of triangles
/// whose label changed. Cost: O(F · depth).
int fixAncestral(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                 std::vector<int>& labels);
/// Alg. 2, one pass: a triangle with a neighbour on another branch gets the nearest common
/// ancestor of the two labels. Returns the number of changed triangles. Cost: O(F · depth).
int fixInosculation(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                    std::vector<int>& labels);
/// Alternates Alg. 1 and Alg. 2 until no neighbouring pair violates the tree (one pass of each
/// need not suffice: an ancestral relabelling can create a new skip-level contact). Returns the
/// number of passes; stops after maxPasses.
int relabelUntilValid(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                      std::vector<int>& labels, int maxPasses = 1000);

}  // namespace sm
