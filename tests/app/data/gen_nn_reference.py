#!/usr/bin/python3
"""Reference values for tests/app/test_nn_*.cpp, computed with PyTorch (1.13, CPU, float32).

Run with Debian's interpreter (the one that has torch):  /usr/bin/python3 gen_nn_reference.py
and paste the printed arrays into the tests. Every tensor is filled from the formula
    value[k] = scale * sin(0.7 * k + phase)     (k = row-major index, computed in double)
which the C++ tests reproduce (`formula(rows, cols, scale, phase)`), so no files are shared.
"""
import math

import torch
import torch.nn.functional as F

torch.set_num_threads(1)


def formula(rows, cols, scale, phase):
    v = [scale * math.sin(0.7 * k + phase) for k in range(rows * cols)]
    return torch.tensor(v, dtype=torch.float32).reshape(rows, cols)


def literal(x):
    s = "%.9g" % x
    return (s if any(c in s for c in ".e") else s + ".0") + "f"


def emit(name, t):
    """Prints `constexpr float name[] = {...};` wrapped at 100 columns."""
    lines, line = [], "constexpr float %s[] = {" % name
    for x in t.detach().reshape(-1).tolist():
        item = literal(x) + ", "
        if len(line) + len(item) > 100:
            lines.append(line.rstrip())
            line = "    "
        line += item
    lines.append(line.rstrip(", ") + "};")
    print("\n".join(lines))


def loss_of(out, w):
    return (out * w).sum()


def linear_case():
    lin = torch.nn.Linear(3, 4)
    with torch.no_grad():
        lin.weight.copy_(formula(4, 3, 0.5, 0.1))
        lin.bias.copy_(formula(1, 4, 0.3, 0.2).reshape(4))
    x = formula(5, 3, 1.0, 0.3).requires_grad_()
    y = lin(x)
    loss_of(y, formula(5, 4, 1.0, 0.4)).backward()
    print("// Linear(3, 4), N = 5")
    emit("kLinearY", y)
    emit("kLinearDW", lin.weight.grad)
    emit("kLinearDb", lin.bias.grad)
    emit("kLinearDx", x.grad)


def elu_case():
    x = formula(2, 5, 2.0, 0.5).requires_grad_()
    y = F.elu(x)
    loss_of(y, formula(2, 5, 1.0, 0.6)).backward()
    print("// ELU(alpha = 1)")
    emit("kEluY", y)
    emit("kEluDx", x.grad)


def gru_case():
    cell = torch.nn.GRUCell(3, 4)
    with torch.no_grad():
        cell.weight_ih.copy_(formula(12, 3, 0.5, 1.0))
        cell.weight_hh.copy_(formula(12, 4, 0.5, 1.1))
        cell.bias_ih.copy_(formula(1, 12, 0.3, 1.2).reshape(12))
        cell.bias_hh.copy_(formula(1, 12, 0.3, 1.3).reshape(12))
    T, N = 3, 2
    x = formula(T * N, 3, 1.0, 1.4).requires_grad_()
    h0 = formula(N, 4, 0.5, 1.5).requires_grad_()
    h, outs = h0, []
    for t in range(T):  # step-major rows, as GRUCell::forward_sequence
        h = cell(x[t * N:(t + 1) * N], h)
        outs.append(h)
    h_all = torch.cat(outs, 0)
    loss_of(h_all, formula(T * N, 4, 1.0, 1.6)).backward()
    print("// GRUCell(3, 4), T = 3, N = 2, given h0")
    emit("kGruH", h_all)
    emit("kGruGrads", torch.cat([p.grad.reshape(-1) for p in
                                 (cell.weight_ih, cell.weight_hh, cell.bias_ih, cell.bias_hh)]))
    emit("kGruDx", x.grad)
    emit("kGruDh0", h0.grad)


class Mixer(torch.nn.Module):
    """pymarl2 modules/mixers/nmix.py Mixer (hypernet_layers = 2, abs)."""

    def __init__(self, n_agents, state_dim, embed_dim, hypernet_embed):
        super().__init__()
        self.n_agents, self.state_dim, self.embed_dim = n_agents, state_dim, embed_dim
        self.hyper_w1 = torch.nn.Sequential(torch.nn.Linear(state_dim, hypernet_embed),
                                            torch.nn.ReLU(inplace=True),
                                            torch.nn.Linear(hypernet_embed, embed_dim * n_agents))
        self.hyper_b1 = torch.nn.Linear(state_dim, embed_dim)
        self.hyper_w2 = torch.nn.Sequential(torch.nn.Linear(state_dim, hypernet_embed),
                                            torch.nn.ReLU(inplace=True),
                                            torch.nn.Linear(hypernet_embed, embed_dim))
        self.hyper_b2 = torch.nn.Sequential(torch.nn.Linear(state_dim, embed_dim),
                                            torch.nn.ReLU(inplace=True),
                                            torch.nn.Linear(embed_dim, 1))

    def forward(self, qvals, states):
        b, t, _ = qvals.size()
        qvals = qvals.reshape(b * t, 1, self.n_agents)
        states = states.reshape(-1, self.state_dim)
        w1 = self.hyper_w1(states).view(-1, self.n_agents, self.embed_dim).abs()
        b1 = self.hyper_b1(states).view(-1, 1, self.embed_dim)
        w2 = self.hyper_w2(states).view(-1, self.embed_dim, 1).abs()
        b2 = self.hyper_b2(states).view(-1, 1, 1)
        hidden = F.elu(torch.matmul(qvals, w1) + b1)
        y = torch.matmul(hidden, w2) + b2
        return y.view(b, t, -1)


def fill_parameters(module):
    """Parameter i (in named_parameters order) = formula(rows, cols, 0.5, 2 + 0.1 i); returns
    the (name, parameter) list."""
    params = list(module.named_parameters())
    with torch.no_grad():
        for i, (_, p) in enumerate(params):
            rows, cols = (p.shape[0], p.shape[1]) if p.dim() == 2 else (1, p.shape[0])
            p.copy_(formula(rows, cols, 0.5, 2.0 + 0.1 * i).reshape(p.shape))
    return params


def mixer_case():
    n, S, E, Hy, N = 3, 4, 3, 5, 4
    mixer = Mixer(n, S, E, Hy)
    params = fill_parameters(mixer)
    q = formula(N, n, 1.0, 3.0).requires_grad_()
    s = formula(N, S, 1.0, 3.1)
    y = mixer(q.view(1, N, n), s.view(1, N, S)).reshape(N, 1)
    loss_of(y, formula(N, 1, 1.0, 3.2)).backward()
    print("// nmix Mixer(n_agents 3, state 4, embed 3, hypernet 5), N = 4; parameters in order:")
    print("// " + " ".join(name for name, _ in params))
    emit("kMixerQtot", y)
    emit("kMixerDq", q.grad)
    emit("kMixerGrads", torch.cat([p.grad.reshape(-1) for _, p in params]))


def sequential(widths):
    """torch's Sequential(Linear, ReLU, ..., Linear), or a bare Linear for one layer."""
    layers = []
    for j in range(len(widths) - 1):
        if j > 0:
            layers.append(torch.nn.ReLU())
        layers.append(torch.nn.Linear(widths[j], widths[j + 1]))
    return layers[0] if len(layers) == 1 else torch.nn.Sequential(*layers)


class DuplexMixer(torch.nn.Module):
    """The QPLEX mixer as pymarl2's learner evaluates it (docs/qmix.md): the value part
    sum_i (w_i q_i + v_i) plus, from a second call, the advantage part
    sum_i stopgrad(w_i (q_i - max_i)) (lambda_i - 1), lambda from K attention heads."""

    def __init__(self, n, S, A, hyper, kernels, adv_layers, adv_embed):
        super().__init__()
        self.n = n
        self.hyper_w_final = sequential([S, hyper, n])
        self.V = sequential([S, hyper, n])
        mid = [adv_embed] * (adv_layers - 1)
        self.si_weight = torch.nn.Module()
        self.si_weight.key_extractors = torch.nn.ModuleList([sequential([S] + mid + [1]) for _ in range(kernels)])
        self.si_weight.agents_extractors = torch.nn.ModuleList([sequential([S] + mid + [n]) for _ in range(kernels)])
        self.si_weight.action_extractors = torch.nn.ModuleList(
            [sequential([S + n * A] + mid + [n]) for _ in range(kernels)])

    def heads(self, s, u):
        x = torch.cat([s, u], dim=1)
        lam = 0
        for key, agents, action in zip(self.si_weight.key_extractors, self.si_weight.agents_extractors,
                                       self.si_weight.action_extractors):
            lam = lam + (key(s).abs() + 1e-10) * torch.sigmoid(agents(s)) * torch.sigmoid(action(x))
        return lam

    def forward(self, q, s, u, max_q):
        w = self.hyper_w_final(s).abs() + 1e-10
        v = self.V(s)
        value = (w * q + v).sum(dim=1, keepdim=True)
        adv = ((w * q + v) - (w * max_q + v)).detach()
        return value + (adv * (self.heads(s, u) - 1.0)).sum(dim=1, keepdim=True)


def duplex_mixer_case():
    n, S, A, hyper, kernels, layers, embed, N = 3, 4, 2, 5, 2, 2, 3, 4
    mixer = DuplexMixer(n, S, A, hyper, kernels, layers, embed)
    params = fill_parameters(mixer)
    q = formula(N, n, 1.0, 3.0).requires_grad_()
    s = formula(N, S, 1.0, 3.1)
    u = torch.zeros(N, n * A)
    for r in range(N):
        for i in range(n):
            u[r, i * A + (r + i) % A] = 1.0
    max_q = q.detach() + formula(N, n, 0.5, 3.3).abs()
    y = mixer(q, s, u, max_q)
    loss_of(y, formula(N, 1, 1.0, 3.2)).backward()
    print("// QPLEX DuplexMixer(n 3, state 4, actions 2, hypernet 5, kernels 2, adv layers 2, adv embed 3), N = 4;")
    print("// u[r, i A + (r + i) % A] = 1, max_q = q + |formula(N, n, 0.5, 3.3)|; parameters in order:")
    print("// " + " ".join(name for name, _ in params))
    emit("kDuplexQtot", y)
    emit("kDuplexDq", q.grad)
    emit("kDuplexGrads", torch.cat([p.grad.reshape(-1) for _, p in params]))


def optimiser_case(name, make, steps=3):
    p = torch.nn.Parameter(formula(2, 3, 1.0, 4.0))
    opt = make([p])
    rows = []
    for t in range(1, steps + 1):
        p.grad = formula(2, 3, 1.0, 5.0 + t)
        opt.step()
        rows.append(p.detach().clone().reshape(-1))
    emit(name, torch.cat(rows))


def optimiser_cases():
    print("// p0 = formula(2, 3, 1, 4); step t = 1..3 uses grad formula(2, 3, 1, 5 + t); p after each")
    optimiser_case("kAdamDefault", lambda ps: torch.optim.Adam(ps, lr=0.01))
    optimiser_case("kAdamDecay", lambda ps: torch.optim.Adam(ps, lr=0.05, betas=(0.8, 0.95),
                                                             eps=1e-6, weight_decay=0.1))
    optimiser_case("kRmspropDefault", lambda ps: torch.optim.RMSprop(ps, lr=0.01, alpha=0.99,
                                                                     eps=1e-8))
    optimiser_case("kRmspropDecay", lambda ps: torch.optim.RMSprop(ps, lr=0.02, alpha=0.9, eps=1e-5,
                                                                   weight_decay=0.05))


def clip_case():
    a = torch.nn.Parameter(torch.zeros(2, 3))
    b = torch.nn.Parameter(torch.zeros(1, 4))
    a.grad = formula(2, 3, 1.0, 6.0)
    b.grad = formula(1, 4, 2.0, 6.1)
    norm = torch.nn.utils.clip_grad_norm_([a, b], 1.0)
    print("// clip_grad_norm_([formula(2,3,1,6), formula(1,4,2,6.1)], 1.0)")
    print("constexpr double kClipNorm = %.9g;" % norm.item())
    emit("kClipGrads", torch.cat([a.grad.reshape(-1), b.grad.reshape(-1)]))


if __name__ == "__main__":
    print("// Generated by tests/app/data/gen_nn_reference.py (torch %s)" % torch.__version__)
    linear_case()
    elu_case()
    gru_case()
    mixer_case()
    duplex_mixer_case()
    optimiser_cases()
    clip_case()
