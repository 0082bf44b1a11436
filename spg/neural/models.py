"""The paper's neural modules (App. "Architecture for neural modules"), PyTorch, CPU.

Layer shapes follow the paper's listings. Each module also carries fixed (non-learned)
normalisation buffers fitted on the training split, so a checkpoint is self-contained: callers
pass raw boxes (x1, y1, x2, y2, d) and get raw boxes / logits back.
"""

from __future__ import annotations

import torch
import torch.nn as nn
import torch.nn.functional as F

N_DIRECTIONS = 5
N_ACTIONS = 6


def _norm_buffers(module: nn.Module, **sizes: int) -> None:
    """Register named normalisation buffers (zeros / ones) of the given sizes."""
    for name, size in sizes.items():
        init = torch.zeros(size) if name.endswith("mean") else torch.ones(size)
        module.register_buffer(name, init)


class ActionSimulator(nn.Module):
    """move_head as a network (paper: ActionSimulatorNetwork): head box + direction -> next box.

    The direction's one-hot (5-d) goes through the action-semantics encoder, the normalised box
    through the argument encoder; their product is decoded (Tanh) into the step's box delta in
    units of `delta_scale`, and added to the input box.
    """

    # normalisation buffers, registered by _norm_buffers and saved in the checkpoint
    box_mean: torch.Tensor
    box_std: torch.Tensor
    delta_scale: torch.Tensor

    def __init__(self, hidden_size: int = 256) -> None:
        super().__init__()
        self.hidden_size = hidden_size
        self.action_semantics_encoder = nn.Sequential(
            nn.Linear(N_DIRECTIONS, hidden_size), nn.ReLU(), nn.Linear(hidden_size, hidden_size), nn.ReLU()
        )
        self.argument_encoder = nn.Sequential(
            nn.Linear(5, hidden_size), nn.ReLU(), nn.Linear(hidden_size, hidden_size), nn.ReLU()
        )
        self.decoder = nn.Sequential(
            nn.Linear(hidden_size, hidden_size), nn.ReLU(), nn.Linear(hidden_size, 5), nn.Tanh()
        )
        _norm_buffers(self, box_mean=5, box_std=5, delta_scale=5)

    def normalised_delta(self, boxes: torch.Tensor, directions: torch.Tensor) -> torch.Tensor:
        """Predicted (next - box) / delta_scale, in (-1, 1)."""
        a = F.one_hot(directions.long(), N_DIRECTIONS).to(boxes.dtype)
        x = (boxes - self.box_mean) / self.box_std
        return self.decoder(self.action_semantics_encoder(a) * self.argument_encoder(x))

    def forward(self, boxes: torch.Tensor, directions: torch.Tensor) -> torch.Tensor:
        """Next head boxes (B, 5) for head boxes (B, 5) and direction indices (B,)."""
        return boxes + self.normalised_delta(boxes, directions) * self.delta_scale


class ReactivePolicy(nn.Module):
    """pi_neural (paper: NeuralSearch): 10 inputs (head box, next expected box) -> 6 action logits.

    The 10 inputs are presented as the normalised head box and the normalised difference
    next - head (a fixed affine re-coding of the same 10 numbers).
    """

    # normalisation buffers, registered by _norm_buffers and saved in the checkpoint
    box_mean: torch.Tensor
    box_std: torch.Tensor
    diff_scale: torch.Tensor

    def __init__(self, action_space: int = N_ACTIONS, hidden_size: int = 256) -> None:
        super().__init__()
        self.action_space = action_space
        self.fc1 = nn.Linear(10, hidden_size)
        self.bn1 = nn.Identity()
        self.fc2 = nn.Linear(hidden_size, hidden_size)
        self.bn2 = nn.Identity()
        self.fc3 = nn.Linear(hidden_size, hidden_size)
        self.bn3 = nn.Identity()
        self.fc4 = nn.Linear(hidden_size, action_space)
        _norm_buffers(self, box_mean=5, box_std=5, diff_scale=5)

    def forward(self, head: torch.Tensor, next_box: torch.Tensor) -> torch.Tensor:
        """Action logits (B, 6) in POLICY_ACTIONS order."""
        x = torch.cat([(head - self.box_mean) / self.box_std, (next_box - head) / self.diff_scale], dim=-1)
        x = F.relu(self.bn1(self.fc1(x)))
        x = F.relu(self.bn2(self.fc2(x)))
        x = F.relu(self.bn3(self.fc3(x)))
        return self.fc4(x)


class TableClassifier(nn.Module):
    """On-table classifier (paper: TableClassifier): box -> logit of 'resting on the table'."""

    # normalisation buffers, registered by _norm_buffers and saved in the checkpoint
    box_mean: torch.Tensor
    box_std: torch.Tensor

    def __init__(self) -> None:
        super().__init__()
        self.fc1 = nn.Linear(5, 16)
        self.bn1 = nn.BatchNorm1d(16)
        self.fc2 = nn.Linear(16, 16)
        self.bn2 = nn.BatchNorm1d(16)
        self.fc3 = nn.Linear(16, 16)
        self.bn3 = nn.BatchNorm1d(16)
        self.fc4 = nn.Linear(16, 1)
        self.bn4 = nn.BatchNorm1d(1)
        self.sigmoid = nn.Sigmoid()
        _norm_buffers(self, box_mean=5, box_std=5)

    def forward(self, boxes: torch.Tensor) -> torch.Tensor:
        """Logits (B,); apply `sigmoid` (or use `probability`) for P(on table)."""
        x = (boxes - self.box_mean) / self.box_std
        x = F.relu(self.bn1(self.fc1(x)))
        x = F.relu(self.bn2(self.fc2(x)))
        x = F.relu(self.bn3(self.fc3(x)))
        return self.bn4(self.fc4(x)).squeeze(-1)

    def probability(self, boxes: torch.Tensor) -> torch.Tensor:
        """P(on table) (B,)."""
        return self.sigmoid(self.forward(boxes))


class VAE(nn.Module):
    """Random-position predictor (paper: VAE) over boxes of blocks resting on the table."""

    # normalisation buffers, registered by _norm_buffers and saved in the checkpoint
    box_mean: torch.Tensor
    box_std: torch.Tensor

    def __init__(self, input_dim: int = 5, latent_dim: int = 4) -> None:
        super().__init__()
        self.input_dim, self.latent_dim = input_dim, latent_dim
        w = 512
        self.fc1, self.bn1 = nn.Linear(input_dim, w), nn.BatchNorm1d(w)
        self.fc2, self.bn2 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc3, self.bn3 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc4, self.bn4 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc51 = nn.Linear(w, latent_dim)
        self.fc52 = nn.Linear(w, latent_dim)
        self.fc5, self.bn5 = nn.Linear(latent_dim, w), nn.BatchNorm1d(w)
        self.fc6, self.bn6 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc7, self.bn7 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc8, self.bn8 = nn.Linear(w, w), nn.BatchNorm1d(w)
        self.fc9 = nn.Linear(w, input_dim)
        _norm_buffers(self, box_mean=input_dim, box_std=input_dim)

    def encode(self, boxes: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Posterior mean and log-variance (B, latent) of raw boxes."""
        x = (boxes - self.box_mean) / self.box_std
        for fc, bn in (
            (self.fc1, self.bn1),
            (self.fc2, self.bn2),
            (self.fc3, self.bn3),
            (self.fc4, self.bn4),
        ):
            x = F.relu(bn(fc(x)))
        return self.fc51(x), self.fc52(x)

    def decode_normalised(self, z: torch.Tensor) -> torch.Tensor:
        """Normalised boxes (B, 5) for latents (B, latent)."""
        x = z
        for fc, bn in (
            (self.fc5, self.bn5),
            (self.fc6, self.bn6),
            (self.fc7, self.bn7),
            (self.fc8, self.bn8),
        ):
            x = F.relu(bn(fc(x)))
        return self.fc9(x)

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        """Raw boxes (B, 5) for latents (B, latent)."""
        return self.decode_normalised(z) * self.box_std + self.box_mean

    def forward(self, boxes: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Reparameterised reconstruction (normalised), mean and log-variance."""
        mu, logvar = self.encode(boxes)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar)
        return self.decode_normalised(z), mu, logvar

    @torch.no_grad()
    def sample(self, n: int, generator: torch.Generator | None = None) -> torch.Tensor:
        """n raw boxes drawn from the prior (call in eval mode)."""
        z = torch.randn(n, self.latent_dim, generator=generator)
        return self.decode(z)
