"""The paper's reported numbers (Tables 1-4 and the MCTS-variants figure), for side-by-side tables."""

from __future__ import annotations

# Table 1: program accuracy (simple, complex).
PROGRAM_ACCURACY = {
    "SPG (paper)": (1.00, 0.83),
    "GPT-4V": (0.33, 0.00),
    "GPT-4": (0.78, 0.00),
}
# Table 1's purely neural baselines: reported as NA (their outputs are not physically grounded).
PROGRAM_ACCURACY_NOT_APPLICABLE: tuple[str, ...] = ("SD+G", "SD")
# Table 2: in-distribution (Dataset I) IoU and MSE(1e-3): (iou, iou_se, mse, mse_se) simple, complex.
IN_DISTRIBUTION = {
    "SPG (paper)": ((0.96, 0.00, 0.01, 0.00), (0.85, 0.02, 2.06, 1.02)),
    "GPT-4V": ((0.75, 0.01, 4.33, 0.41), (0.50, 0.02, 7.29, 1.10)),
    "GPT-4": ((0.89, 0.01, 1.36, 0.26), (0.28, 0.02, 13.5, 1.65)),
    "SD+G": ((0.74, 0.01, 1.42, 0.29), (0.61, 0.02, 2.43, 0.48)),
    "SD": ((0.49, 0.01, 1.48, 0.24), (0.46, 0.02, 3.71, 1.53)),
}
# Table 3: OOD (Dataset III): (iou, rd%, mse) simple, complex.
OUT_OF_DISTRIBUTION = {
    "SPG (paper)": ((0.89, 7.27, 0.43), (0.80, 5.74, 1.49)),
    "GPT-4V": ((0.58, 23.33, 13.2), (0.29, 41.64, 10.9)),
    "GPT-4": ((0.78, 12.61, 5.51), (0.13, 53.87, 19.1)),
    "SD+G": ((0.27, 63.25, 6.21), (0.15, 74.72, 14.2)),
    "SD": ((0.24, 51.84, 6.86), (0.15, 67.67, 11.6)),
}
# Table 4: Dataset II (reversed names): (acc, iou, mse) simple, complex.
REVERSED_NAMES = {
    "SPG (paper)": ((0.88, 0.86, 1.74), (0.78, 0.78, 3.93)),
    "GPT-4V": ((0.23, 0.71, 3.92), (0.00, 0.09, 21.29)),
    "GPT-4": ((0.67, 0.78, 3.16), (0.00, 0.00, 22.73)),
}
# Figure "MCTS variants": accuracy 0.933 at 4 000 expansions (+L+P); +L-P needs 512 000.
MCTS_VARIANTS = {"mcts+l+p": (4000, 0.933), "mcts+l-p": (512000, 0.933)}
# The paper's cost (its "Computational Requirements: Details" appendix).
MINUTES_PER_CONCEPT_GPU = 12.0
