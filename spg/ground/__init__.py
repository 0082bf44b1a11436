"""Ground types every stage shares: demonstrations and tasks (demonstration.py), and which objects a
demonstration moved (alignment.py). Below sketch, demos, plan and generalize; above world."""
