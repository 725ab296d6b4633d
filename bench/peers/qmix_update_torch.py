#!/usr/bin/python3
"""One QMIX update, spd_app against the same update in PyTorch on CPU, side by side.

The PyTorch side is the update of the SPD code (pymarl2 NQLearner with NRNNAgent and the nmix
Mixer): the agent network unrolled step by step over the T+1 states as pymarl2's MAC does, the
target network likewise without gradients, double-Q argmax, the target mixer over all states,
TD(lambda) targets (lambda 0.6, gamma 0.99), masked 0.5 * td^2 loss, backward, global gradient
clipping at 10 and one Adam step (lr 1e-3). Shapes default to SPD's MPE workload: 128 episodes x
50 steps x 4 agents, 12-float observations, 48-float state, 5 actions, GRU 256.

    /usr/bin/python3 bench/peers/qmix_update_torch.py --build build/release [--threads 2] [--reps 5]

spd_app runs with --threads threads; PyTorch is timed with 1 and with --threads threads and its
faster time is the one the speed-up is computed against.
"""
import argparse, json, os, subprocess, sys, time

import torch
import torch.nn as nn
import torch.nn.functional as F


class NRNNAgent(nn.Module):
    def __init__(self, input_shape, hidden, n_actions):
        super().__init__()
        self.hidden = hidden
        self.fc1 = nn.Linear(input_shape, hidden)
        self.rnn = nn.GRUCell(hidden, hidden)
        self.fc2 = nn.Linear(hidden, n_actions)

    def forward(self, inputs, hidden_state):
        b, a, e = inputs.size()
        x = F.relu(self.fc1(inputs.view(-1, e)), inplace=True)
        hh = self.rnn(x, hidden_state.reshape(-1, self.hidden))
        return self.fc2(hh).view(b, a, -1), hh.view(b, a, -1)


class Mixer(nn.Module):
    def __init__(self, n_agents, state_dim, embed=32, hyper=64):
        super().__init__()
        self.n_agents, self.state_dim, self.embed = n_agents, state_dim, embed
        self.hyper_w1 = nn.Sequential(nn.Linear(state_dim, hyper), nn.ReLU(inplace=True), nn.Linear(hyper, embed * n_agents))
        self.hyper_w2 = nn.Sequential(nn.Linear(state_dim, hyper), nn.ReLU(inplace=True), nn.Linear(hyper, embed))
        self.hyper_b1 = nn.Linear(state_dim, embed)
        self.hyper_b2 = nn.Sequential(nn.Linear(state_dim, embed), nn.ReLU(inplace=True), nn.Linear(embed, 1))

    def forward(self, qvals, states):
        b, t, _ = qvals.size()
        qvals = qvals.reshape(b * t, 1, self.n_agents)
        states = states.reshape(-1, self.state_dim)
        w1 = self.hyper_w1(states).view(-1, self.n_agents, self.embed).abs()
        b1 = self.hyper_b1(states).view(-1, 1, self.embed)
        w2 = self.hyper_w2(states).view(-1, self.embed, 1).abs()
        b2 = self.hyper_b2(states).view(-1, 1, 1)
        hidden = F.elu(torch.matmul(qvals, w1) + b1)
        return (torch.matmul(hidden, w2) + b2).view(b, t, -1)


def build_td_lambda_targets(rewards, terminated, mask, target_qs, gamma, td_lambda):
    ret = target_qs.new_zeros(*target_qs.shape)
    ret[:, -1] = target_qs[:, -1] * (1 - torch.sum(terminated, dim=1))
    for t in range(ret.shape[1] - 2, -1, -1):
        ret[:, t] = td_lambda * gamma * ret[:, t + 1] + mask[:, t] * (
            rewards[:, t] + (1 - td_lambda) * gamma * target_qs[:, t + 1] * (1 - terminated[:, t]))
    return ret[:, 0:-1]


def unroll(agent, inputs, B, n, H):
    hidden = inputs.new_zeros(B, n, H)
    outs = []
    for t in range(inputs.shape[1]):
        q, hidden = agent(inputs[:, t].contiguous(), hidden)  # pymarl builds each step anew
        outs.append(q)
    return torch.stack(outs, dim=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--batch", type=int, default=128)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--agents", type=int, default=4)
    ap.add_argument("--obs", type=int, default=12)
    ap.add_argument("--state", type=int, default=48)
    ap.add_argument("--actions", type=int, default=5)
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    torch.manual_seed(0)
    B, T, n, O, S, A, H = a.batch, a.steps, a.agents, a.obs, a.state, a.actions, a.hidden
    in_dim = O + A + n
    agent, target_agent = NRNNAgent(in_dim, H, A), NRNNAgent(in_dim, H, A)
    mixer, target_mixer = Mixer(n, S), Mixer(n, S)
    target_agent.load_state_dict(agent.state_dict())
    target_mixer.load_state_dict(mixer.state_dict())
    params = list(agent.parameters()) + list(mixer.parameters())
    opt = torch.optim.Adam(params, lr=1e-3)

    obs = torch.rand(B, T + 1, n, O) * 2 - 1
    state = torch.rand(B, T + 1, S) * 2 - 1
    actions = torch.randint(0, A, (B, T + 1, n, 1))
    last = torch.cat([torch.zeros(B, 1, n, A), F.one_hot(actions[:, :-1, :, 0], A).float()], dim=1)
    ids = torch.eye(n).expand(B, T + 1, n, n)
    inputs = torch.cat([obs, last, ids], dim=-1)  # pymarl's _build_inputs, built once per batch
    avail = torch.ones(B, T + 1, n, A)
    rewards = (torch.rand(B, T, 1) > 0.8).float() * 10
    terminated = torch.zeros(B, T, 1)
    terminated[:, -1] = 1
    mask = torch.ones(B, T, 1)
    mask[:, 1:] = mask[:, 1:] * (1 - terminated[:, :-1])

    def update():
        mac_out = unroll(agent, inputs, B, n, H)
        chosen = torch.gather(mac_out[:, :-1], dim=3, index=actions[:, :-1]).squeeze(3)
        with torch.no_grad():
            target_mac_out = unroll(target_agent, inputs, B, n, H)
            detach = mac_out.clone().detach()
            detach[avail == 0] = -9999999
            cur_max = detach.max(dim=3, keepdim=True)[1]
            target_max = torch.gather(target_mac_out, 3, cur_max).squeeze(3)
            target_max = target_mixer(target_max, state)
            targets = build_td_lambda_targets(rewards, terminated, mask, target_max, 0.99, 0.6)
        chosen = mixer(chosen, state[:, :-1])
        td = chosen - targets.detach()
        loss = 0.5 * ((td * mask) ** 2).sum() / mask.sum()
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 10)
        opt.step()
        return float(loss)

    # PyTorch's CPU threading can make more threads slower (here: 2 threads ~4x slower than 1,
    # OpenBLAS and torch's OpenMP pools competing), so it is timed at 1 thread and at --threads,
    # and its best time is the one compared.
    torch_times = {}
    for threads in sorted({1, a.threads}):
        torch.set_num_threads(threads)
        update()
        times = []
        for _ in range(a.reps):
            t0 = time.perf_counter()
            loss = update()
            times.append(time.perf_counter() - t0)
        times.sort()
        torch_times[threads] = times[len(times) // 2]
    torch_s = min(torch_times.values())

    exe = os.path.join(a.build, "bench", "peers", "qmix_update_peer")
    if not os.path.exists(exe):
        sys.exit(f"qmix_update_torch.py: {exe} not found; build the benchmarks first (scripts/build.sh release)")
    cmd = [exe, "--batch", str(B), "--steps", str(T), "--agents", str(n), "--obs", str(O), "--state", str(S),
           "--actions", str(A), "--hidden", str(H), "--reps", str(a.reps), "--threads", str(a.threads)]
    ours = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip())
    print(json.dumps({"torch": torch.__version__, "threads": a.threads,
                      "torch_update_s_by_threads": {str(k): round(v, 4) for k, v in torch_times.items()},
                      "torch_update_s": round(torch_s, 4),
                      "torch_loss": loss, **ours,
                      "speedup_vs_torch": round(torch_s / ours["update_s"], 2)}))


if __name__ == "__main__":
    main()
