"""A stand-in for the anchors folder's SB3 script in bench.training_speed_anchors_smoke: the same
output line at once, with made-up figures; seed 1 does not reach 475, as a real run may not."""
import argparse
import json

p = argparse.ArgumentParser()
p.add_argument("--seed", type=int, default=0)
p.add_argument("--steps", type=int, default=50_000)
args = p.parse_args()
reached = args.seed != 1
print(json.dumps({"anchor": "fake DQN", "seed": args.seed,
                  "seconds_to_475": 30.0 if reached else None,
                  "steps_to_475": 32000 if reached else None, "training_seconds": 60.0,
                  "steps": args.steps, "final_mean_return_20": 500.0}))
