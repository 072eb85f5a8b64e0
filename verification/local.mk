## verification: build fragment
