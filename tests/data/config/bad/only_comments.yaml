# a device file with nothing in it

   
