task: door
robot: ur5e
steps: 84000
eval_episodes: 5
eval_mean_return: 257.7955954
eval_std_return: 9.398062305
eval_success_rate: 0
