objects:
  - shape: sphere
,
