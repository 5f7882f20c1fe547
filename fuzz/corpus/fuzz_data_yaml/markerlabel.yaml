# Written by MarkerLabel 0.1.0 from demo.mlproj.
path: /tmp/dataset
train: images/train
val: images/val
test: images/test
nc: 3
names:
  0: 'C-CS1-O'
  1: 'C-CS1-I'
  2: "M-RS2-O"
