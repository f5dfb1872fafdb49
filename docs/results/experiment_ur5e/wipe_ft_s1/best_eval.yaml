task: wipe
robot: ur5e
steps: 60000
eval_episodes: 5
eval_mean_return: 110.6935309
eval_std_return: 41.35492305
eval_success_rate: 0
