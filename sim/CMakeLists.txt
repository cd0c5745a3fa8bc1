# kinecal::sim — MuJoCo simulation of two weld-coupled robots (issue 4). Filled in by the sim work.
