# The paper's setting with stochastic policies: as resco_ingolstadt7.yaml, but each
# signal samples its phase from the softmax of its linear scores at temperature 50.
# Over ingolstadt7's full hour, random linear policies jam the network (every one of
# them far worse than uniform random switching), while at T=50 the best random
# policies beat the uniform-random and fixed-time controllers and an episode costs
# about 3.7 s of SUMO (docs/results.md). Resumable from its store:
#   tscobs search --config configs/resco_ingolstadt7_softmax50.yaml \
#       --db runs/ingolstadt7_softmax50.sqlite
problem: ingolstadt7
options:
  groups: phase+approach+wait+queue+speed
  policy: softmax
  temperature: 50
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
