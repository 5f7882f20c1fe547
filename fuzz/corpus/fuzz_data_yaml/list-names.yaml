path: ../datasets/rcll  # relative
train: [images/train, extra/train.txt]
val: images/val
names: ['a', "b", c]
kpt_shape: [4, 3]
flip_idx: [1, 0, 3, 2]
