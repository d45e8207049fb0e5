# The nodelet, the standalone node, launch checks and rostests.
