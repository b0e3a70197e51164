name: geometric_fig4
start: 0
stop: null
