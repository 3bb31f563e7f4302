# A quick look at the traffic study, a few minutes on a laptop: ingolstadt7's 7 signals
# over the first 10 minutes of its hour (60 decisions instead of 360), 40 random linear
# policies per mask, the best quarter as the tail, Hill Climbing from the full space.
# The numbers are real SUMO rollouts, but at this budget only large differences are
# significant; configs/resco_ingolstadt7.yaml is the paper's setting.
#   tscobs search --config configs/quick.yaml
problem: ingolstadt7
options:
  groups: phase+approach+wait+queue+speed
  policy: linear
  end_time: 58200
policies: 40
rollouts: 1
tail: 0.25
alpha: 0.05
# The calibrated paired test with Holm's correction over each step's neighbours
# (docs/statistics.md); the paper's rule is test: welch with correction: none.
test: paired
correction: holm
seed: 0
start: all
strategy: best
batch_size: 5
