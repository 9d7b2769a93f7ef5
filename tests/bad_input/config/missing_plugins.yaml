version: 1
cell:
  name: WUSTER
