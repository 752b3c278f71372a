"""GR(1) specs of agents: motion models, objectives, and the scenario → spec compiler."""
