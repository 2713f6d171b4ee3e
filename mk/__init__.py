"""The job lists of the project (the paper's studies, the repro of its claims, the ablation) and the
machinery they share: run specifications, the runner, cost, Slurm, analysis, verdicts and figures."""
