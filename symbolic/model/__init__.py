"""The model: the contact forces as vectors, the balances, the recursion and its solutions."""
