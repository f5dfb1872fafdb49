# Layered after config/transfer_door_ur5e.yaml (the paper profile): QAvatar's flows are those fit
# with the authors' schedule (Adam 1e-5, 5 000 epochs, no early stop, the final weights kept:
# `qavatar fit-flow --profile paper --schedule authors`, manifest key paper_authors) instead of
# the early-stopped ones (issue 21).
transfer:
  ros__parameters:
    qavatar:
      flow_profile: paper_authors
