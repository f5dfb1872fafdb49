task: door
robot: ur5e
steps: 100000
eval_episodes: 5
eval_mean_return: 274.5671543
eval_std_return: 129.9677103
eval_success_rate: 0
