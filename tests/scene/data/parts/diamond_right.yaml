include: [common.yaml]
