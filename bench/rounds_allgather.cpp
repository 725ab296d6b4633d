// The exchange of one pretraining round under MPI, as spd_app makes it (docs/benchmarks.md,
// "Skills in parallel"): each of R ranks encodes its share of Z MPE episodes (50 steps, 4
// synergy nodes: url::RoundEpisode), allgathers them through the app's ProcessGroup and decodes
// all Z. Prints, on rank 0, the mean and median seconds per exchange over the rounds.
//   mpirun -n R rounds_allgather [--skills Z] [--rounds N] [--steps S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/mpi_processes.hpp"
#include "url/skill_episode.hpp"

int main(int argc, char** argv) {
  int skills = 10, rounds = 2000, steps = 50;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (a == "--skills") skills = v;
    else if (a == "--rounds") rounds = v;
    else if (a == "--steps") steps = v;
    else {
      std::fprintf(stderr, "rounds_allgather: unknown option %s (--skills, --rounds, --steps)\n", a.c_str());
      return 2;
    }
  }
  spd::cli::RunProcesses processes;
  spd::SingleProcess alone;
  spd::ProcessGroup& group = processes.group() ? *processes.group() : alone;
  std::vector<spd::url::RoundEpisode> mine;
  for (int z = group.rank(); z < skills; z += group.size()) {
    spd::url::RoundEpisode e;
    e.report.skill = z;
    e.report.steps = steps;
    e.positions.assign(std::size_t(steps) * 8, 0.25f * float(z));
    mine.push_back(e);
  }
  std::vector<double> seconds;
  std::size_t bytes = 0;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t got = 0;
    for (const std::string& part : group.allgather(spd::url::encode_round_episodes(mine))) {
      got += spd::url::decode_round_episodes(part).size();
      bytes += part.size();
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (got != std::size_t(skills)) {
      std::fprintf(stderr, "rounds_allgather: %zu episodes arrived, not %d\n", got, skills);
      return 1;
    }
  }
  if (group.rank() == 0) {
    double sum = 0;
    for (double s : seconds) sum += s;
    std::sort(seconds.begin(), seconds.end());
    std::printf("ranks %d, skills %d, %d rounds, %zu bytes per round: mean %.1f us, median %.1f us per exchange\n",
                group.size(), skills, rounds, bytes / std::size_t(rounds), 1e6 * sum / rounds,
                1e6 * seconds[seconds.size() / 2]);
  }
  return 0;
}
