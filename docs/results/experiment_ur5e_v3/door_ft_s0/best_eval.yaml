task: door
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 245.0125586
eval_std_return: 294.013425
eval_success_rate: 0.4
