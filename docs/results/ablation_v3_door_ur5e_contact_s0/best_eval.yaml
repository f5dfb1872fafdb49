task: door
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 929.6992903
eval_std_return: 29.01982624
eval_success_rate: 1
