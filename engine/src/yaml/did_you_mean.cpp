// "Did you mean" suggestions for misspelt names, by edit distance; see yaml_reader.hpp.
#include <algorithm>

#include "yaml/yaml_reader.hpp"

namespace kbc::yaml {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Else a name spelt out whose candidate is short for it, or the reverse: `epsilon` for `eps`, `iter` for
  // `iterations` (the one nearest in length; the shorter at least 3 characters, so that `e` suggests nothing).
  constexpr std::size_t shortest_prefix = 3;
  const auto length_gap = [&](const std::string& c) {
    return c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
  };
  if (best.empty())
    for (const auto& c : candidates) {
      const std::string_view shorter = c.size() < name.size() ? std::string_view(c) : name;
      const std::string_view longer = c.size() < name.size() ? name : std::string_view(c);
      if (shorter.size() >= shortest_prefix && longer.substr(0, shorter.size()) == shorter &&
          (best.empty() || length_gap(c) < length_gap(best)))
        best = c;
    }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace kbc::yaml
