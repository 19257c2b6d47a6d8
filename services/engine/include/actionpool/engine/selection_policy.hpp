#pragma once
// How a pool picks among its candidates after computing eq. 5.1 (thesis §5.2, SPEC §1.2).
#include <optional>
#include <string_view>

namespace actionpool::engine {

enum class SelectionPolicy {
  Greedy,       // max λ; ties by age (older first), then id
  Roulette,     // probability ∝ λ, seeded RNG
  Exploratory,  // max of λ − w·ln(1 + n), n = how often that Action definition was selected
};

std::string_view to_string(SelectionPolicy policy);
std::optional<SelectionPolicy> parse_selection_policy(std::string_view text);

}  // namespace actionpool::engine
