task: door
robot: ur5e
steps: 48000
eval_episodes: 5
eval_mean_return: 929.2810486
eval_std_return: 12.75372111
eval_success_rate: 1
