task: door
robot: ur5e
steps: 6000
eval_episodes: 5
eval_mean_return: 79.40522043
eval_std_return: 7.238805199
eval_success_rate: 0
