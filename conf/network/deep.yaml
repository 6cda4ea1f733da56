# Both disturbances by deep networks, every layer adapted (quadnn/nn/deep.py; Patil et al. 2022):
# two hidden layers of 8 sigmoid units; gains as the paper network's (docs/choices.md).
defaults:
  - position: deep
  - attitude: deep
