<sdf version='1.6'><model name='x'/></sdf>
