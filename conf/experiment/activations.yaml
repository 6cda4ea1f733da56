# @package _global_
# activation x hidden width of both networks, adaptive controller, paper wind (15 jobs):
#   python experiments/fly.py -m experiment=activations
defaults:
  - override /controller: adaptive
  - override /wind: paper
name: activations
figures: false
network:
  attitude:
    activation: ${network.position.activation}
    hidden: ${network.position.hidden}
hydra:
  sweeper:
    params:
      network.position.activation: sigmoid,tanh,gaussian,softsign,silu
      network.position.hidden: 5,10,20
