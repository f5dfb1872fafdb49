task: door
robot: ur5e
steps: 96000
eval_episodes: 5
eval_mean_return: 285.2111195
eval_std_return: 235.2756953
eval_success_rate: 0.2
