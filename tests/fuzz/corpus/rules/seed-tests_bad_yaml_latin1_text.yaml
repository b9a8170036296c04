steps: 10
name: café
