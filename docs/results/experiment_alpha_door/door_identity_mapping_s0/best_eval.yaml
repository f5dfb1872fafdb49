task: door
robot: ur5e
steps: 98000
eval_episodes: 5
eval_mean_return: 608.9962588
eval_std_return: 410.2958434
eval_success_rate: 0.6
