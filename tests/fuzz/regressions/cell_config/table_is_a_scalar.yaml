version: 1
cell:
  table: 5
  slots: 3
plugins: {}
