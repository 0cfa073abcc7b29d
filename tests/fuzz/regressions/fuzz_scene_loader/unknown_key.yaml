objects:
  - shape: sphere
    radus: 2
