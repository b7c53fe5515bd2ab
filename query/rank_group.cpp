#include "rank_group.hpp"

#include <cstdlib>

namespace isopart {
namespace {

class CompletedMinimum final : public PendingMinimum {
 public:
  explicit CompletedMinimum(std::vector<double> values) : values_(std::move(values)) {}
  bool test() override { return true; }
  const std::vector<double>& values() const override { return values_; }

 private:
  std::vector<double> values_;
};

}  // namespace

std::unique_ptr<PendingMinimum> LocalGroup::start_minimum(std::vector<double> values) {
  return std::make_unique<CompletedMinimum>(std::move(values));
}

void LocalGroup::abort(int exit_code) {
  std::_Exit(exit_code);
}

void agree(RankGroup& group, const std::optional<std::string>& failure) {
  // One byte per rank: '0' fine, '1' failed, then the message.
  Message mine(1, failure ? '1' : '0');
  if (failure) mine.append(*failure);
  Message verdict(1, '0');
  for (const Message& m : group.gather(mine, 0))
    if (!m.empty() && m[0] == '1') {
      verdict = m;
      break;
    }
  group.broadcast(verdict, 0);
  if (!verdict.empty() && verdict[0] == '1') {
    const bool report = group.rank() == 0;
    throw GroupFailure(report ? verdict.substr(1) : std::string(), report);
  }
}

}  // namespace isopart
