# Sample applications. The viewer arrives with issue 8.
