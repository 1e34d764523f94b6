<?xml version='1.0' encoding='US-ASCII' ?>
<!-- A 1 -> 1 model written by hand to the reference library's doc/lwpr_xml.dtd, in the
     reference writer's layout (tabs, %12.6f). One trustworthy field, one PLS projection:
     y(x) = beta0 + beta (x - mean_x) = 1.5 + 2 (x - 0.4) near c = 0.5. -->
<LWPR name='hand written' nIn='1' nOut='1' kernel='Gaussian'>
	<integer name='n_data'> nan </integer>
	<vector name='mean_x' length='1'>
	     0.400000
	</vector>
	<vector name='var_x' length='1'>
	 1.000000e-02
	</vector>
	<integer name='diag_only'> 1 </integer>
	<integer name='update_D'> 1 </integer>
	<integer name='meta'> 0 </integer>
	<scalar name='meta_rate'>   250.000000 </scalar>
	<scalar name='penalty'> 1.000000e-06 </scalar>
	<matrix name='init_alpha' rows='1' columns='1'>
	    50.000000
	</matrix>
	<vector name='norm_in' length='1'>
	     1.000000
	</vector>
	<vector name='norm_out' length='1'>
	     1.000000
	</vector>
	<matrix name='init_D' rows='1' columns='1'>
	     4.000000
	</matrix>
	<matrix name='init_M' rows='1' columns='1'>
	     2.000000
	</matrix>
	<scalar name='w_gen'>     0.100000 </scalar>
	<scalar name='w_prune'>     1.000000 </scalar>
	<scalar name='init_lambda'>     0.999000 </scalar>
	<scalar name='final_lambda'>     0.999990 </scalar>
	<scalar name='tau_lambda'>     0.999900 </scalar>
	<scalar name='init_S2'> 1.000000e-10 </scalar>
	<scalar name='add_threshold'>     0.500000 </scalar>
	<SubModel out_dim='0' numRFS='1'>
		<integer name='n_pruned'> 0 </integer>
		<ReceptiveField nReg='1'>
			<matrix name='D' rows='1' columns='1'>
			     4.000000
			</matrix>
			<matrix name='M' rows='1' columns='1'>
			     2.000000
			</matrix>
			<matrix name='alpha' rows='1' columns='1'>
			    50.000000
			</matrix>
			<scalar name='beta0'>     1.500000 </scalar>
			<vector name='beta' length='1'>
			     2.000000
			</vector>
			<vector name='c' length='1'>
			     0.500000
			</vector>
			<matrix name='SXresYres' rows='1' columns='1'>
			     1.000000
			</matrix>
			<vector name='SSs2' length='1'>
			    10.000000
			</vector>
			<vector name='SSYres' length='1'>
			    20.000000
			</vector>
			<matrix name='SSXres' rows='1' columns='1'>
			    10.000000
			</matrix>
			<matrix name='U' rows='1' columns='1'>
			     1.000000
			</matrix>
			<matrix name='P' rows='1' columns='1'>
			     1.000000
			</matrix>
			<vector name='H' length='1'>
			     0.000000
			</vector>
			<vector name='r' length='1'>
			     0.000000
			</vector>
			<matrix name='h' rows='1' columns='1'>
			     0.000000
			</matrix>
			<matrix name='b' rows='1' columns='1'>
			     3.912023
			</matrix>
			<vector name='sum_w' length='1'>
			   100.000000
			</vector>
			<vector name='sum_e_cv2' length='1'>
			     1.000000
			</vector>
			<scalar name='sum_e2'>     0.500000 </scalar>
			<scalar name='SSp'>     0.100000 </scalar>
			<vector name='n_data' length='1'>
			   100.000000
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='1'>
			     0.999000
			</vector>
			<vector name='mean_x' length='1'>
			     0.400000
			</vector>
			<vector name='var_x' length='1'>
			 1.000000e-02
			</vector>
			<scalar name='w'>     0.000000 </scalar>
			<vector name='s' length='1'>
			     0.000000
			</vector>
		</ReceptiveField>
	</SubModel>
</LWPR>
