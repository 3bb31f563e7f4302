# The paper's setting: RESCO's ingolstadt7 (7 controlled signals, 360 decisions of 10 s,
# 57,600-61,200 s), the five RESCO feature groups, 500 random linear policies per mask,
# one rollout each, the best 15 % as the right tail, Welch's t-test at alpha 0.05,
# Hill Climbing from the full space.
#   tscobs search --config configs/resco_ingolstadt7.yaml
# Costs hours on 2 cores (each episode of a random linear policy is 6-12 s of SUMO): it
# writes every rollout to the store as it goes, and the same command resumes it.
problem: ingolstadt7
options:
  groups: phase+approach+wait+queue+speed
  policy: linear
policies: 500
rollouts: 1
tail: 0.15
alpha: 0.05
# The calibrated paired test with Holm's correction over each step's neighbours
# (docs/statistics.md); the paper's rule is test: welch with correction: none.
test: paired
correction: holm
seed: 0
start: all
strategy: best
batch_size: 10
