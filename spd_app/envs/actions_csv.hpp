#pragma once
// The ACTIONS.csv format both replays read (docs/mpe.md and docs/football.md, "Replay"): one row
// per step of comma-separated integer actions, one per agent; blank lines are skipped; the first
// non-blank line may be a header whose fields are all names (starting with a letter or '_'),
// one per agent. The parser returns the first problem as data, so that each replay keeps the
// wording of its own messages.
#include <cstddef>
#include <string_view>
#include <vector>

namespace spd::envs {

enum class ActionsCsvProblem { None, HeaderWidth, RowWidth, NotInteger, OutOfRange };

struct ActionsCsvError {
  ActionsCsvProblem problem = ActionsCsvProblem::None;
  std::size_t line = 0;    // 1-based line of the text
  std::size_t step = 0;    // 1-based action row (RowWidth, NotInteger, OutOfRange)
  std::size_t column = 0;  // 0-based field (NotInteger, OutOfRange)
  std::size_t fields = 0;  // fields on the line (HeaderWidth, RowWidth)
  std::string_view field;  // the field's text, a view into the input (NotInteger)
  int value = 0;           // the action (OutOfRange)
};

struct ActionsCsv {
  std::vector<std::vector<int>> rows;  // the rows read before the error, if any
  ActionsCsvError error;               // problem None when the whole text was read
};

// `agents` actions per row, each in [0, num_actions); `blanks` are the characters trimmed around
// lines and fields (the two replays have always trimmed different sets).
ActionsCsv parse_actions_csv(std::string_view text, std::size_t agents, int num_actions,
                             std::string_view blanks);

}  // namespace spd::envs
